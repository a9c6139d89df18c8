#pragma once
// Closed-loop quadrotor: plant (quadrotor_model.hpp) + flight controller
// (quadrotor_controller.hpp) + ground contact, collision and landing detection against a
// CollisionWorld. One step() = one controller update followed by one integration step with
// the rotor commands held (zero-order hold), then the contact checks.
//
// Flight phases:
//   kLanded  — resting on the ground, rotors at minimum speed. Leaves it (event kTakeOff)
//              as soon as the command is not `land`.
//   kFlying  — controller active. Touching the ground gently (vertical speed ≤
//              max_touchdown_speed_mps, horizontal ≤ max_touchdown_horizontal_speed_mps,
//              tilt ≤ max_touchdown_tilt_rad) puts the vehicle at rest on it (inelastic,
//              no sliding); harder is a crash into "ground".
//              Landing detection: in ground contact, `land` commanded, and the speed
//              before each contact projection below landed_speed_mps for landed_confirm_s
//              → event kLanded, phase kLanded, rotors idle.
//   kCrashed — an obstacle or the ground was hit: event kCollision, the mission is over;
//              the state stays where it was hit (velocities and rotors zeroed), commands
//              are ignored.
//
// Collision geometry: the centre of mass and the four rotor hubs (arm length l along the
// body axes, see quadrotor_model.hpp) are tested against CollisionWorld::obstacle_at after
// every step. At 1 kHz and 5 m/s the vehicle moves 5 mm per step, so no tunnelling through
// facades thicker than that.
//
// Without a world (nullptr) there is no ground and no obstacle: free space.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "services/vehicle_dynamics/core/collision_world.hpp"
#include "services/vehicle_dynamics/core/quadrotor_controller.hpp"
#include "services/vehicle_dynamics/core/quadrotor_model.hpp"
#include "services/vehicle_dynamics/core/status.hpp"

namespace argus::dynamics {

enum class FlightPhase : int { kLanded = 0, kFlying = 1, kCrashed = 2 };

enum class EventKind : int {
  kCollision = 0,  ///< obstacle or hard ground impact: mission over
  kLanded = 1,     ///< landing detected
  kTakeOff = 2,    ///< left the kLanded phase
};

[[nodiscard]] constexpr const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::kCollision: return "collision";
    case EventKind::kLanded: return "landed";
    case EventKind::kTakeOff: return "take-off";
  }
  return "unknown";
}

struct VehicleEvent {
  EventKind kind = EventKind::kCollision;
  int64_t step = 0;        ///< step index k at which the event was detected (state k)
  int64_t stamp_ns = 0;    ///< simulation time of that step
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();       ///< vehicle centre, world
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();     ///< at detection (pre-impact)
  Eigen::Vector3d contact_point_m = Eigen::Vector3d::Zero();  ///< point found inside (collision)
  std::string object;      ///< what was hit: obstacle name, or "ground"
  int object_id = -1;      ///< CollisionWorld id; −1 for ground or non-collision events
};

struct QuadrotorSimParams {
  QuadrotorParams vehicle;
  ControllerParams controller;
  /// Initial state. A vehicle at or below the ground height starts kLanded on the ground;
  /// above it starts kFlying holding its altitude and heading.
  QuadrotorState initial_state;
  Integrator integrator = Integrator::kRk4;

  /// Height of the centre of mass above the ground when resting [m] (landing gear).
  double rest_height_m = 0.0;
  /// Vertical touchdown speed bound [m/s]: gentler is contact, harder a crash. Above the
  /// controller's max descent rate (1.5 m/s) so that a commanded descent never crashes.
  double max_touchdown_speed_mps = 2.0;
  double max_touchdown_horizontal_speed_mps = 1.0;  ///< idem horizontal
  double max_touchdown_tilt_rad = 0.35;             ///< idem |φ|, |θ|
  double landed_speed_mps = 0.3;                    ///< landing detection speed bound
  double landed_confirm_s = 0.2;                    ///< landing detection hold time
};

/// Throws argus::Error (usage) for bad values (vehicle and controller included).
void validate(const QuadrotorSimParams& p);

class QuadrotorSim {
 public:
  /// `world` may be null (free space). Throws argus::Error (usage) for invalid parameters.
  QuadrotorSim(const QuadrotorSimParams& params, std::shared_ptr<const CollisionWorld> world);

  /// Validates and stores the command (used from the next step on). Non-finite fields or
  /// an unknown vertical mode: rejected (counted), the previous command stays.
  CommandOutcome set_command(const NavCommand& cmd);

  /// Advances by dt_s; `step_after`/`stamp_after_ns` (the index and time of the new state)
  /// only label the events this step produces. Returns the event of the step, if any.
  std::optional<VehicleEvent> step(double dt_s, int64_t step_after, int64_t stamp_after_ns);

  [[nodiscard]] const QuadrotorState& state() const { return model_.state(); }
  [[nodiscard]] FlightPhase phase() const { return phase_; }
  [[nodiscard]] bool in_ground_contact() const { return in_contact_; }
  [[nodiscard]] const NavCommand& command() const { return cmd_; }
  [[nodiscard]] const ControllerOutput& controller_output() const {
    return controller_.last_output();
  }
  [[nodiscard]] const QuadrotorParams& vehicle_params() const { return model_.params(); }
  [[nodiscard]] uint64_t rejected_command_count() const { return rejected_; }
  [[nodiscard]] uint64_t saturation_count() const { return controller_.saturation_count(); }
  /// Steps whose integration produced a non-finite state (the step was discarded).
  [[nodiscard]] uint64_t numeric_fault_count() const { return numeric_faults_; }

 private:
  std::optional<VehicleEvent> check_collision(const Eigen::Vector3d& velocity_before, double t_s);
  std::optional<VehicleEvent> handle_ground(const Eigen::Vector3d& velocity_before, double dt_s);
  VehicleEvent crash(EventKind kind, const Eigen::Vector3d& velocity,
                     const Eigen::Vector3d& contact, std::string object, int id);

  QuadrotorSimParams params_;
  std::shared_ptr<const CollisionWorld> world_;
  QuadrotorModel model_;
  QuadrotorController controller_;
  NavCommand cmd_;
  FlightPhase phase_ = FlightPhase::kFlying;
  bool in_contact_ = false;
  double landed_timer_s_ = 0.0;
  uint64_t rejected_ = 0;
  uint64_t numeric_faults_ = 0;
};

}  // namespace argus::dynamics
