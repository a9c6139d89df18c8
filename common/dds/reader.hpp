#pragma once
// Typed (or raw) DataReader, RAII. The DDS listener thread only takes samples into a queue;
// the service's own thread calls take() and does the work (DESIGN.md rule 1). Buffers are
// recycled, so a steady stream allocates nothing per sample once warm.

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/core/time.hpp"
#include "common/dds/participant.hpp"

namespace argus::dds {

/// What DDS says about a sample beside its data.
struct SampleMeta {
  int64_t source_timestamp_ns = 0;     ///< writer's write time (DDS source timestamp, wall)
  int64_t reception_timestamp_ns = 0;  ///< DDS reception time (wall)
  int64_t taken_monotonic_ns = 0;      ///< when the listener took it (CLOCK_MONOTONIC)
  uint64_t writer_sequence = 0;        ///< the writer's sequence number of this sample
  std::array<uint8_t, 16> writer_guid{};
};

struct ReaderOptions {
  /// Samples held for the service thread; beyond it the oldest is dropped and counted.
  size_t queue_capacity = 64;
};

/// The type-independent part of a reader (implemented in participant.cpp).
class ReaderBase : public GuardedEndpoint {
 public:
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;
  ~ReaderBase() override;

  [[nodiscard]] const std::string& topic_name() const { return topic_name_; }
  [[nodiscard]] int matched() const;
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;
  /// Samples received, dropped from a full queue, and reported lost by DDS.
  [[nodiscard]] uint64_t received() const { return received_.load(); }
  [[nodiscard]] uint64_t dropped() const { return dropped_.load(); }
  [[nodiscard]] uint64_t lost() const { return lost_.load(); }
  [[nodiscard]] fdds::DataReader* native() const;

  bool recreate_if_unused() override;

 protected:
  ReaderBase(Participant& participant, const std::string& topic, fdds::TypeSupport type,
             const std::string& profile);
  /// Takes every available sample; called on the listener thread.
  using DrainFn = void (*)(ReaderBase* self, fdds::DataReader* reader);
  /// Creates the DataReader; called by the derived constructor once its queue exists, so that
  /// no callback can reach a half-built object. The listener calls `drain` directly, not a
  /// virtual function: a class derived from Reader (RawReader) rewrites the object's vtable
  /// pointer in its constructor and destructor, while callbacks may already (or still) run on
  /// the DDS thread; a virtual call would read that pointer meanwhile (a data race, found by
  /// TSan in the launcher's first-sample readers).
  void start(DrainFn drain);
  /// Stops callbacks and deletes the DataReader (and leaves the match guard first, so that it
  /// cannot re-create it meanwhile); the derived destructor calls it first.
  void stop();

  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> dropped_{0};

 private:
  class Listener : public fdds::DataReaderListener {
   public:
    explicit Listener(ReaderBase* owner) : owner_(owner) {}
    void on_data_available(fdds::DataReader* reader) override { owner_->drain_(owner_, reader); }
    void on_subscription_matched(fdds::DataReader*,
                                 const fdds::SubscriptionMatchedStatus& status) override;
    void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override;

   private:
    ReaderBase* owner_;
  };

  Participant& participant_;
  std::string topic_name_;
  fdds::TypeSupport type_;
  std::string profile_;
  Listener listener_{this};
  [[nodiscard]] fdds::DataReader* create_native();
  void guard_added();

  DrainFn drain_ = nullptr;  // set before the DataReader exists
  mutable std::mutex native_mutex_;  // guards reader_ against a re-creation by the match guard
  fdds::DataReader* reader_ = nullptr;
  int recreations_ = 0;              // guarded by native_mutex_
  mutable std::mutex match_mutex_;
  mutable std::condition_variable matched_cv_;
  int matched_ = 0;  // guarded by match_mutex_
  std::atomic<uint64_t> lost_{0};
};

/// Fills SampleMeta from a SampleInfo.
void fill_meta(const fdds::SampleInfo& info, SampleMeta* meta);

template <typename PubSubType>
class Reader : public ReaderBase {
 public:
  using Message = typename PubSubType::type;

  Reader(Participant& participant, const std::string& topic, const std::string& profile,
         ReaderOptions options = {})
      : Reader(participant, topic, fdds::TypeSupport(new PubSubType()), profile, options) {}
  Reader(Participant& participant, const std::string& topic, fdds::TypeSupport type,
         const std::string& profile, ReaderOptions options = {})
      : ReaderBase(participant, topic, std::move(type), profile), options_(options) {
    if (options_.queue_capacity == 0) options_.queue_capacity = 1;
    start([](ReaderBase* self, fdds::DataReader* reader) { static_cast<Reader*>(self)->drain(reader); });
  }
  ~Reader() override { stop(); }

  /// Moves the oldest queued sample into `out` (its old buffer is recycled). Waits up to
  /// `timeout`; false if nothing arrived.
  bool take(Message& out, SampleMeta* meta = nullptr,
            std::chrono::nanoseconds timeout = std::chrono::nanoseconds::zero()) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (ready_.empty() && timeout.count() > 0) {
      data_cv_.wait_for(lock, timeout, [this] { return !ready_.empty(); });
    }
    if (ready_.empty()) return false;
    Slot slot = std::move(ready_.front());
    ready_.pop_front();
    std::swap(out, *slot.message);
    if (meta != nullptr) *meta = slot.meta;
    free_.push_back(std::move(slot.message));
    return true;
  }

  /// Samples waiting in the queue.
  [[nodiscard]] size_t queued() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return ready_.size();
  }

 private:
  void drain(fdds::DataReader* reader) {
    for (;;) {
      std::unique_ptr<Message> buffer;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!free_.empty()) {
          buffer = std::move(free_.back());
          free_.pop_back();
        }
      }
      if (!buffer) buffer = std::make_unique<Message>();
      fdds::SampleInfo info;
      if (reader->take_next_sample(buffer.get(), &info) != ReturnCode_t::RETCODE_OK) {
        std::lock_guard<std::mutex> lock(mutex_);
        free_.push_back(std::move(buffer));
        return;
      }
      if (!info.valid_data) {
        std::lock_guard<std::mutex> lock(mutex_);
        free_.push_back(std::move(buffer));
        continue;
      }
      Slot slot{std::move(buffer), {}};
      fill_meta(info, &slot.meta);
      slot.meta.taken_monotonic_ns = time::monotonic_ns();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (ready_.size() >= options_.queue_capacity) {
          free_.push_back(std::move(ready_.front().message));
          ready_.pop_front();
          dropped_.fetch_add(1);
        }
        ready_.push_back(std::move(slot));
      }
      received_.fetch_add(1);
      data_cv_.notify_one();
    }
  }

  struct Slot {
    std::unique_ptr<Message> message;
    SampleMeta meta;
  };
  ReaderOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable data_cv_;
  std::deque<Slot> ready_;                       // guarded by mutex_
  std::vector<std::unique_ptr<Message>> free_;  // guarded by mutex_
};

}  // namespace argus::dds
