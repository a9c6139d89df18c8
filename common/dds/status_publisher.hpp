#pragma once
// The ServiceStatus heartbeat every service publishes on topics::kServiceStatus: at a fixed
// period and at once on every state change. The launcher reads "ready" from it; people read
// the counters (`argus topic echo system/status`).

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "argus/msg/systemPubSubTypes.h"
#include "common/core/time.hpp"
#include "common/dds/writer.hpp"

namespace argus::dds {

class StatusPublisher {
 public:
  /// Starts publishing with state SERVICE_STARTING every `period_s` seconds.
  StatusPublisher(Participant& participant, const std::string& service, double period_s);
  /// Publishes the last state once more and stops the heartbeat thread.
  ~StatusPublisher();
  StatusPublisher(const StatusPublisher&) = delete;
  StatusPublisher& operator=(const StatusPublisher&) = delete;

  /// Changes the state (published at once) with a human-readable reason.
  void set_state(msg::ServiceState state, const std::string& text);
  void add_in(uint64_t n = 1) { in_.fetch_add(n); }
  void add_out(uint64_t n = 1) { out_.fetch_add(n); }
  void add_input_error(uint64_t n = 1) { input_errors_.fetch_add(n); }
  void add_dropped(uint64_t n = 1) { dropped_.fetch_add(n); }
  /// Flags a step of the wall clock under this service's REALTIME stamps: a warning in the
  /// log, the `clock_steps` counter and the status text (published at once; state unchanged).
  void report_clock_step(const time::ClockStep& step);
  /// The stamp of REALTIME data: `clock` read, a step of it reported as above.
  int64_t wall_stamp(time::WallClock& clock);
  [[nodiscard]] uint64_t clock_steps() const { return clock_steps_.load(); }
  [[nodiscard]] msg::ServiceState state() const;

 private:
  void run();
  void publish_locked();

  Participant& participant_;  // its match faults are counted in the status
  Writer<msg::ServiceStatusPubSubType> writer_;
  std::string service_;
  int64_t period_ns_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  msg::ServiceStatus status_;  // guarded by mutex_
  bool changed_ = true;        // guarded by mutex_
  bool stop_ = false;          // guarded by mutex_
  std::atomic<uint64_t> in_{0}, out_{0}, input_errors_{0}, dropped_{0}, clock_steps_{0};
  std::thread thread_;
};

/// Name of a ServiceState for logs ("READY").
[[nodiscard]] const char* state_name(msg::ServiceState state);

}  // namespace argus::dds
