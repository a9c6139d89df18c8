#include "common/dds/lockstep_master.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <sstream>
#include <thread>

#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/topics.hpp"

namespace argus::dds {

LockstepMaster::LockstepMaster(Participant& participant, std::vector<std::string> services,
                               double timeout_s)
    : participant_(participant),
      gate_(std::move(services)),
      timeout_s_(timeout_s),
      steps_(participant, topics::kStepDone, qos::kLossless, ReaderOptions{4096}),
      statuses_(participant, topics::kServiceStatus, qos::kStatus) {
  for (const auto& svc : gate_.services()) latest_stamp_[svc] = std::numeric_limits<int64_t>::min();
}

bool LockstepMaster::participant_of(const std::string& participant, const std::string& service) {
  return participant == service ||
         (participant.size() > service.size() && participant.compare(0, service.size(), service) == 0 &&
          participant[service.size()] == '_');
}

bool LockstepMaster::take_report() {
  msg::StepDone done;
  if (!steps_.take(done, nullptr, std::chrono::milliseconds(100))) return false;
  const std::string svc = done.service().to_string();
  if (!gate_.on_done(svc, done.step())) return false;
  auto& latest = latest_stamp_[svc];
  latest = std::max(latest, static_cast<int64_t>(done.header().stamp_ns()));
  ++reports_;
  return true;
}

std::string LockstepMaster::wait_ready(
    const std::function<bool()>& stop,
    const std::function<bool(const std::set<std::string>& ready)>& also) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::nanoseconds(time::s_to_ns(timeout_s_));
  std::set<std::string> ready;
  msg::ServiceStatus st;
  for (;;) {
    while (statuses_.take(st)) {
      if (st.state() == msg::SERVICE_READY || st.state() == msg::SERVICE_RUNNING) {
        ready.insert(st.service().to_string());
      }
    }
    std::vector<std::string> missing;
    for (const auto& s : gate_.services()) {
      if (ready.count(s) == 0) missing.push_back(s);
    }
    // Their StepDone writers must have matched our reader too, or a first report is lost.
    const bool reports_matched = steps_.matched() >= static_cast<int>(gate_.services().size());
    // With DDS Security: every peer this participant has discovered is matched (a pair whose
    // key material Fast DDS lost is re-created by the participant's match guard meanwhile;
    // before step 0 nothing has been sent, so nothing is lost).
    const size_t unmatched = participant_.unmatched_pairs();
    if (missing.empty() && reports_matched && unmatched == 0 && (!also || also(ready))) return "";
    if (stop()) return "";
    if (std::chrono::steady_clock::now() >= deadline) {
      std::ostringstream why;
      for (const auto& s : missing) why << "lockstep service '" << s << "' never reported READY on system/status; ";
      if (missing.empty() && !reports_matched) why << "not every lockstep service's step reports were matched; ";
      if (missing.empty() && reports_matched && unmatched > 0) {
        why << unmatched << " discovered DDS Security endpoint pairs never matched (see the warnings above); ";
      } else if (missing.empty() && reports_matched) {
        why << "the lockstep services came up but their readers were not seen; ";
      }
      why << "check the names (a service's `name`) and that the services run on this domain in "
             "LOCKSTEP mode";
      return why.str();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string LockstepMaster::wait_caught_up(const std::function<bool()>& stop) {
  const auto timeout = std::chrono::nanoseconds(time::s_to_ns(timeout_s_));
  auto last_progress = std::chrono::steady_clock::now();
  while (!gate_.caught_up()) {
    if (stop()) return "";
    if (take_report()) {
      last_progress = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_progress > timeout) {
      std::ostringstream why;
      why << "no step report for " << timeout_s_ << " s from: " << gate_.behind();
      return why.str();
    }
  }
  return "";
}

std::string LockstepMaster::wait_for_stamp(int64_t stamp_ns, const std::function<bool()>& stop) {
  const auto timeout = std::chrono::nanoseconds(time::s_to_ns(timeout_s_));
  auto last_progress = std::chrono::steady_clock::now();
  const auto behind = [&] {
    std::string out;
    for (const auto& [svc, latest] : latest_stamp_) {
      if (latest < stamp_ns) out += (out.empty() ? "" : ", ") + svc;
    }
    return out;
  };
  while (!behind().empty()) {
    if (stop()) return "";
    if (take_report()) {
      last_progress = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_progress > timeout) {
      std::ostringstream why;
      why << "no report of the step at t = " << time::ns_to_s(stamp_ns) << " s for " << timeout_s_
          << " s from: " << behind();
      return why.str();
    }
  }
  return "";
}

}  // namespace argus::dds
