#pragma once
// Typed (or raw) DataWriter, RAII. Writer<msg::ImagePubSubType> publishes msg::Image;
// RawWriter publishes serialized CDR bytes verbatim under a type name given at run time.

#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>

#include "common/dds/participant.hpp"

namespace argus::dds {

/// The type-independent part of a writer (implemented in participant.cpp).
class WriterBase : public GuardedEndpoint {
 public:
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;
  ~WriterBase() override;

  [[nodiscard]] const std::string& topic_name() const { return topic_name_; }
  /// Readers matched right now.
  [[nodiscard]] int matched() const;
  /// Blocks until at least `count` readers are matched or `timeout` passes.
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;
  /// Samples written and samples that failed to be written since creation.
  [[nodiscard]] uint64_t written() const { return written_.load(); }
  [[nodiscard]] uint64_t failed() const { return failed_.load(); }
  /// Blocks until every matched reader has acknowledged what was written, or `timeout` passes.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);
  /// The DataWriter now (a secure participant's match guard may re-create an unused one).
  [[nodiscard]] fdds::DataWriter* native() const;

  bool recreate_if_unused() override;

 protected:
  WriterBase(Participant& participant, const std::string& topic, fdds::TypeSupport type,
             const std::string& profile);
  /// Writes one sample; false (and counted) on failure.
  bool write_sample(void* sample);

 private:
  class Listener : public fdds::DataWriterListener {
   public:
    explicit Listener(WriterBase* owner) : owner_(owner) {}
    void on_publication_matched(fdds::DataWriter*,
                                const fdds::PublicationMatchedStatus& status) override;

   private:
    WriterBase* owner_;
  };

  void guard_added();

  Participant& participant_;
  std::string topic_name_;
  Listener listener_{this};
  mutable std::mutex native_mutex_;  // guards writer_: written from the service thread, re-created by the guard
  fdds::DataWriter* writer_ = nullptr;
  int recreations_ = 0;              // guarded by native_mutex_
  mutable std::mutex mutex_;
  mutable std::condition_variable matched_cv_;
  int matched_ = 0;  // guarded by mutex_
  std::atomic<uint64_t> written_{0};
  std::atomic<uint64_t> failed_{0};
};

template <typename PubSubType>
class Writer : public WriterBase {
 public:
  using Message = typename PubSubType::type;

  /// Writer on `topic` with the QoS of `profile` (common/dds/qos_profiles.hpp).
  Writer(Participant& participant, const std::string& topic, const std::string& profile)
      : WriterBase(participant, topic, fdds::TypeSupport(new PubSubType()), profile) {}
  /// Writer with an explicit type support (raw types carry their name at run time).
  Writer(Participant& participant, const std::string& topic, fdds::TypeSupport type,
         const std::string& profile)
      : WriterBase(participant, topic, std::move(type), profile) {}

  /// Publishes `message`; false (and counted in failed()) when DDS refuses it.
  bool write(const Message& message) {
    // DataWriter::write takes void*: the sample is only read during serialization.
    return write_sample(const_cast<Message*>(&message));
  }
};

}  // namespace argus::dds
