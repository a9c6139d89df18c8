#include "common/dds/status_publisher.hpp"

#include <unistd.h>

#include <cstdlib>
#include <sstream>

#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/topics.hpp"

namespace argus::dds {

StatusPublisher::StatusPublisher(Participant& participant, const std::string& service,
                                 double period_s)
    : participant_(participant),
      writer_(participant, topics::kServiceStatus, qos::kStatus),
      service_(service),
      period_ns_(time::s_to_ns(period_s)) {
  status_.service(service_);
  status_.pid(static_cast<uint32_t>(::getpid()));
  status_.state(msg::SERVICE_STARTING);
  status_.header().frame_id(service_);
  thread_ = std::thread([this] { run(); });
}

StatusPublisher::~StatusPublisher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  publish_locked();
}

void StatusPublisher::set_state(msg::ServiceState state, const std::string& text) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.state(state);
    status_.text(text.substr(0, msg::STATUS_TEXT_MAX));
    changed_ = true;
  }
  cv_.notify_all();
}

void StatusPublisher::report_clock_step(const time::ClockStep& step) {
  const uint64_t n = clock_steps_.fetch_add(1) + 1;
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(3);
  text << "the wall clock stepped " << (step.step_ns > 0 ? "ahead " : "back ") << std::abs(time::ns_to_s(step.step_ns))
       << " s (step " << n << "); REALTIME stamps jump with it";
  ARGUS_WARN(text.str());
  std::lock_guard<std::mutex> lock(mutex_);
  status_.text(text.str().substr(0, msg::STATUS_TEXT_MAX));
  changed_ = true;
  cv_.notify_all();
}

int64_t StatusPublisher::wall_stamp(time::WallClock& clock) {
  const time::WallClock::Reading now = clock.now();
  if (now.step) report_clock_step(*now.step);
  return now.stamp_ns;
}

msg::ServiceState StatusPublisher::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_.state();
}

void StatusPublisher::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    if (changed_) {
      changed_ = false;
      publish_locked();
    }
    const bool woke = cv_.wait_for(lock, std::chrono::nanoseconds(period_ns_),
                                   [this] { return stop_ || changed_; });
    if (!woke) publish_locked();  // the period passed without a change: heartbeat
  }
}

void StatusPublisher::publish_locked() {
  status_.header().stamp_ns(time::wall_clock_ns());
  status_.messages_in(in_.load());
  status_.messages_out(out_.load());
  status_.input_errors(input_errors_.load());
  status_.dropped(dropped_.load());
  status_.clock_steps(clock_steps_.load());
  status_.match_faults(participant_.match_faults());
  status_.endpoints_recreated(participant_.endpoints_recreated());
  writer_.write(status_);
  status_.header().seq(status_.header().seq() + 1);
}

const char* state_name(msg::ServiceState state) {
  switch (state) {
    case msg::SERVICE_STARTING: return "STARTING";
    case msg::SERVICE_READY: return "READY";
    case msg::SERVICE_RUNNING: return "RUNNING";
    case msg::SERVICE_DEGRADED: return "DEGRADED";
    case msg::SERVICE_STOPPING: return "STOPPING";
    case msg::SERVICE_FAILED: return "FAILED";
  }
  return "UNKNOWN";
}

}  // namespace argus::dds
