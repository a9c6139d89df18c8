#pragma once
// argus-dynamics' DDS node: steps the Simulator (services/vehicle_dynamics/core), publishes the
// quadrotor's VehicleState every state period and its mission events, and applies the
// navigator's NavCommands. In LOCKSTEP mode it is the clock master (DESIGN.md section 5):
// state k goes out, and step k+1 is integrated only after every lockstep service reported
// step k done, with the commands they sent for it.

#include <memory>
#include <vector>
#include <string>

#include "argus/msg/headPubSubTypes.h"
#include "argus/msg/vehiclePubSubTypes.h"
#include "common/app/shutdown.hpp"
#include "common/dds/discovery.hpp"
#include "common/dds/lockstep_master.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/kinematics/pan_tilt_head.hpp"
#include "services/vehicle_dynamics/core/simulator.hpp"
#include "vehicle_dynamics.pb.h"

namespace argus::dynamics {

struct DynamicsSummary {
  uint64_t states = 0;          ///< VehicleState messages published
  uint64_t head_states = 0;     ///< HeadState messages published
  uint64_t commands = 0;        ///< NavCommands and HeadCommands applied
  uint64_t rejected = 0;        ///< commands refused (NaN, unknown mode)
  uint64_t clock_steps = 0;     ///< real time: steps of the wall clock under the stamps
  double simulated_s = 0;
  double elapsed_s = 0;
  std::vector<std::string> events;  ///< "collision at 12.3 s: building 4 at (x, y, z)"
  std::string failure;          ///< why it stopped early (exit 1)
};
[[nodiscard]] std::string format_summary(const DynamicsSummary& s);

/// Simulator parameters from the config (the one mapping). Throws argus::Error (usage).
[[nodiscard]] SimulatorParams simulator_params(const config::VehicleDynamicsConfig& cfg);
/// The head's geometry (base pose, baseline, offsets) from the config.
[[nodiscard]] kinematics::PanTiltHeadGeometry head_geometry(const config::VehicleDynamicsConfig& cfg);
/// The core's command from the wire's; false for a mode the core does not know.
bool from_msg(const msg::NavCommand& in, NavCommand& out);
/// The head plant's command from the wire's; `current` supplies the lens targets the wire
/// leaves NaN ("leave as is"). False for an unknown mode.
bool from_msg(const msg::HeadCommand& in, const HeadState& current, HeadCommand& out);
/// The wire's state from the core's (stamp and step set by the caller).
void to_msg(const QuadrotorSim& q, msg::VehicleState& out);
/// The wire's head state, with both eye poses (stamp and step set by the caller).
void to_msg(const HeadPlant& head, const kinematics::PanTiltHeadGeometry& g, msg::HeadState& out);

class DynamicsNode {
 public:
  DynamicsNode(const config::VehicleDynamicsConfig& cfg, uint32_t domain, app::ShutdownSignal& shutdown);
  DynamicsSummary run();

 private:
  /// False if DDS refused a state (a lockstep run cannot go on without it).
  bool publish_state();
  bool publish_head_state();
  void publish_new_events(DynamicsSummary& s);
  /// Applies the queued commands in order. In lockstep it first waits for the command of this
  /// step (stamped with its time) from every lockstep service that writes commands; an error
  /// text on timeout.
  std::string apply_commands(DynamicsSummary& s);
  /// Takes the commands queued on one reader; in lockstep first waits for the one of this
  /// step from every lockstep service writing on `topic`. `apply` returns the outcome.
  template <class PubSub, class Apply>
  std::string take_commands(dds::Reader<PubSub>& reader, const std::string& topic, Apply apply,
                            DynamicsSummary& s);
  /// Lockstep services that write on `topic` (discovery).
  [[nodiscard]] size_t commanders(const std::string& topic) const;
  void note_outcome(CommandOutcome r, DynamicsSummary& s);

  config::VehicleDynamicsConfig cfg_;
  app::ShutdownSignal& shutdown_;
  bool lockstep_;
  int64_t steps_per_state_;
  Simulator sim_;
  dds::DiscoveryMonitor monitor_;  // before the participant that calls it
  dds::Participant participant_;
  dds::StatusPublisher status_;
  dds::Writer<msg::VehicleStatePubSubType> state_writer_;
  dds::Writer<msg::MissionEventPubSubType> event_writer_;
  dds::Reader<msg::NavCommandPubSubType> command_reader_;
  kinematics::PanTiltHeadGeometry head_geometry_;
  std::unique_ptr<dds::Writer<msg::HeadStatePubSubType>> head_writer_;     // with a head
  std::unique_ptr<dds::Reader<msg::HeadCommandPubSubType>> head_reader_;  // with a head
  msg::HeadState head_msg_;
  uint64_t head_seq_ = 0;
  std::unique_ptr<dds::LockstepMaster> master_;
  msg::VehicleState state_msg_;
  uint64_t state_seq_ = 0, event_seq_ = 0;
  size_t events_published_ = 0;
  bool got_command_ = false;
  bool took_off_ = false;
  bool landed_after_flight_ = false;
  bool got_head_command_ = false;
  /// Lockstep head commands stamped after the current step, applied at their stamps.
  std::vector<msg::HeadCommand> pending_head_;
  CommandOutcome apply_head_command(const msg::HeadCommand& in);
  void apply_due_head_commands(DynamicsSummary& s);
  /// The stamp of a message of this step: simulation time in lockstep, else the wall clock
  /// (a step of it is flagged once, in the summary and the status).
  int64_t stamp_now(int64_t sim_stamp_ns);
  time::WallClock wall_clock_;
};

}  // namespace argus::dynamics
