#pragma once
// The DDS side of a lockstep clock master (DESIGN.md section 5), shared by argus-play and
// argus-dynamics: reads the required services' status (are they READY?) and their StepDone
// reports, and waits on a LockstepGate until they have caught up.
//
//   LockstepMaster m(participant, {"camera", "navigator"}, timeout_s);
//   if (auto why = m.wait_ready(stop); !why.empty()) fail(why);
//   m.gate().add_reader("camera", "vehicle/state"); ...
//   loop: publish step k; m.gate().on_release("vehicle/state");
//         if (auto why = m.wait_caught_up(stop); !why.empty()) fail(why);
// or, for a master that steps simulation time (argus-dynamics), by stamp:
//   loop: publish the state of time t_k; m.wait_for_stamp(t_k, stop);

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "argus/msg/systemPubSubTypes.h"
#include "common/dds/lockstep_gate.hpp"
#include "common/dds/reader.hpp"

namespace argus::dds {

class LockstepMaster {
 public:
  /// `timeout_s`: how long a required service may stay silent (or not come up).
  LockstepMaster(Participant& participant, std::vector<std::string> services, double timeout_s);

  /// Waits until every required service has reported READY or RUNNING on system/status and
  /// `also()` holds (e.g. discovery has seen its readers). Returns an error text naming the
  /// missing services (empty when ready, or when `stop()` became true).
  std::string wait_ready(const std::function<bool()>& stop,
                         const std::function<bool(const std::set<std::string>& ready)>& also = nullptr);
  /// Takes StepDone reports until the gate is caught up. Error text on timeout.
  std::string wait_caught_up(const std::function<bool()>& stop);
  /// Takes StepDone reports until every service has reported an input stamped `stamp_ns` or
  /// later: right however many inputs of one step a service reads (a state and the frame
  /// rendered from it both carry the step's stamp). Error text on timeout.
  std::string wait_for_stamp(int64_t stamp_ns, const std::function<bool()>& stop);

  /// A service's participants are named after it (app::participant_options), some with a
  /// suffix ("<name>_raw").
  [[nodiscard]] static bool participant_of(const std::string& participant, const std::string& service);

  [[nodiscard]] LockstepGate& gate() { return gate_; }
  [[nodiscard]] uint64_t reports() const { return reports_; }
  [[nodiscard]] double timeout_s() const { return timeout_s_; }

 private:
  Participant& participant_;
  LockstepGate gate_;
  double timeout_s_;
  Reader<msg::StepDonePubSubType> steps_;
  Reader<msg::ServiceStatusPubSubType> statuses_;
  uint64_t reports_ = 0;
  std::map<std::string, int64_t> latest_stamp_;  // per service, of its last report

  /// Takes one report (waits up to 100 ms); true if one of a required service arrived.
  bool take_report();
};

}  // namespace argus::dds
