#pragma once
// argus-nav's DDS node: the thin shell around the mission logic and the navigation strategies
// of services/uav_navigator/core. Per forward-camera frame (trigger), with the vehicle state of
// the same stamp (DESIGN.md §3, exact-stamp matching):
//
//   camera/image ─┐                       ┌─► vehicle/nav_command  (stamp = the frame's)
//   vehicle/state ┴─► mission + strategy ─┼─► nav/diagnostics      (idem)
//                                         ├─► vehicle/mission_event (goal reached)
//                                         └─► system/step_done      (LOCKSTEP)
//
// A frame whose state has not arrived yet waits (bounded); a corrupt frame or a NaN state is
// counted and answered with a hold command, never a crash.

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "argus/msg/navigationPubSubTypes.h"
#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/vehiclePubSubTypes.h"
#include "common/app/shutdown.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/step_reporter.hpp"
#include "common/dds/writer.hpp"
#include "services/uav_navigator/core/egomotion_sensors/strategy.hpp"
#include "services/uav_navigator/core/flow_junction/flow_junction.hpp"
#include "services/uav_navigator/core/mission/mission.hpp"
#include "uav_navigator.pb.h"

namespace argus::nav {

/// The core parameters from the config (the one mapping). Throw argus::Error (usage) naming
/// the field for a bad value or an unknown goal name.
[[nodiscard]] Goal goal_of(const config::UavNavigatorConfig& cfg);
[[nodiscard]] MissionParams mission_params(const config::UavNavigatorConfig& cfg);
[[nodiscard]] FlowJunctionParams flow_junction_params(const config::UavNavigatorConfig& cfg);
[[nodiscard]] ego::EgomotionSensorsParams egomotion_params(const config::UavNavigatorConfig& cfg);

/// The vehicle as the core sees it; false for a state with non-finite values.
bool view_of(const msg::VehicleState& s, VehicleView& out);
/// The wire's command from the core's, stamped by the caller.
void to_msg(const Command& c, msg::NavCommand& out);

struct NavSummary {
  uint64_t frames = 0;          ///< frames answered with a command
  uint64_t bad_frames = 0;      ///< undecodable frames (answered with hold)
  uint64_t bad_states = 0;      ///< NaN/Inf states (their frames answered with hold)
  uint64_t unmatched = 0;       ///< frames dropped: no state of their stamp arrived
  uint64_t without_camera = 0;  ///< frames answered with hold: no camera_info had arrived yet
  uint64_t junctions = 0;       ///< junction decisions (flow_junction)
  std::string phase;            ///< the mission phase at the end
  std::string outcome;          ///< "goal reached at (x, y), 0.12 m from the goal", ...
  double elapsed_s = 0;
};
[[nodiscard]] std::string format_summary(const NavSummary& s);

class NavNode {
 public:
  NavNode(const config::UavNavigatorConfig& cfg, uint32_t domain, app::ShutdownSignal& shutdown);
  NavSummary run();

 private:
  /// Decides on one frame with its state; returns the messages published.
  uint32_t handle(const msg::Image& image, const msg::VehicleState& state, NavSummary& s);
  /// Answers a frame that cannot be used (bad pixels, bad state): hold where it is.
  uint32_t answer_hold(int64_t stamp_ns, const std::string& why);
  uint32_t publish(const Command& c, int64_t stamp_ns);
  void fill_strategy_diagnostics();

  config::UavNavigatorConfig cfg_;
  app::ShutdownSignal& shutdown_;
  bool lockstep_;
  Goal goal_;
  Mission mission_;
  std::unique_ptr<FlowJunction> flow_junction_;       // strategy FLOW_JUNCTION
  std::unique_ptr<ego::EgomotionSensors> egomotion_;  // strategy EGOMOTION_SENSORS
  std::optional<ForwardCamera> camera_;               // from camera_info
  std::optional<msg::CameraInfo> mount_info_;         // a camera_info waiting for its state
  bool mount_known_ = false;                          // camera_ has the mount (mount_of)
  dds::Participant participant_;
  dds::StatusPublisher status_;
  dds::Reader<msg::ImagePubSubType> image_reader_;
  dds::Reader<msg::CameraInfoPubSubType> info_reader_;
  dds::Reader<msg::VehicleStatePubSubType> state_reader_;
  dds::Writer<msg::NavCommandPubSubType> command_writer_;
  dds::Writer<msg::NavDiagnosticsPubSubType> diagnostics_writer_;
  dds::Writer<msg::MissionEventPubSubType> event_writer_;
  dds::StepReporter steps_;
  std::map<int64_t, msg::VehicleState> states_;  // by stamp, the recent ones
  std::deque<msg::Image> pending_;               // frames waiting for their state
  // Since when the oldest frame, its state there, has waited for a first camera_info.
  std::optional<std::chrono::steady_clock::time_point> waiting_for_camera_since_;
  msg::NavCommand command_msg_;
  msg::NavDiagnostics diag_msg_;
  VehicleView last_view_{};
  bool have_view_ = false;
  uint64_t seq_ = 0;
  bool goal_announced_ = false;
};

}  // namespace argus::nav
