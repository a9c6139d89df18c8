#pragma once
// Mission logic of seed 002 §4 (Fig. 7), shared by every navigation strategy of argus-nav:
//
//   kTakeOff  climb to and hover at the cruise altitude (10 m) under the altitude PID, no
//             vision ("the visual feedback is not utilized during this operation").
//   kNavigate the strategy flies (its Command is used only in this phase).
//   kApproach inside approach_radius_m (10 m) of the goal: head straight for it, no optical
//             flow ("the optical flow information around the destination point is not
//             descriptive for the destination itself").
//   kLand     inside land_radius_m (1 m): land ("when the error falls under 1 m the vehicle
//             lands automatically").
//   kDone     the vehicle reports it has landed.
//   kFailed   the vehicle reports a collision.
//
// Use per frame:
//   const MissionPhase phase = mission.update(view);     // transitions happen here
//   Command s;                                           // only ask the strategy in kNavigate
//   if (phase == MissionPhase::kNavigate) s = strategy.step(...).command;
//   const Command cmd = mission.command(view, s);
// Pure: no clock (time comes with the view's stamp), no I/O, deterministic.

#include <optional>
#include <string_view>

#include "services/uav_navigator/core/types.hpp"

namespace argus::nav {

enum class MissionPhase { kTakeOff, kNavigate, kApproach, kLand, kDone, kFailed };

/// Why a phase was left.
enum class TransitionReason {
  kReachedCruiseAltitude,  ///< kTakeOff → kNavigate: altitude within tolerance, climb settled
  kWithinApproachRadius,   ///< kNavigate → kApproach: horizontal distance to goal < 10 m
  kWithinLandRadius,       ///< kApproach → kLand: horizontal distance to goal < 1 m
  kLanded,                 ///< kLand → kDone: the vehicle reports landed
  kCollided,               ///< any → kFailed: the vehicle reports a collision
};

[[nodiscard]] std::string_view to_string(MissionPhase phase);
[[nodiscard]] std::string_view to_string(TransitionReason reason);

struct MissionParams {
  double cruise_altitude_m = 10.0;      ///< seed 002 §4: hover at ten metres
  /// Take-off is over when |z - cruise| < this and |vz| < climb_settled_speed_mps [m].
  double altitude_tolerance_m = 0.3;
  double climb_settled_speed_mps = 0.2;
  double approach_radius_m = 10.0;      ///< seed 002 §4: head for the goal inside 10 m
  double land_radius_m = 1.0;           ///< seed 002 §4: land inside 1 m
  double approach_speed_mps = 1.0;      ///< seed 002 §4: 1 m/s
  /// Approach speed = min(approach_speed_mps, gain · distance) [1/s]: slows down so that the
  /// land radius is entered slowly (not in the seed; keeps the landing error small).
  double approach_speed_gain_per_s = 0.4;
  /// Approach: turn on the spot while the heading error exceeds this [rad] (20°).
  double approach_turn_in_place_rad = 0.349;
  /// Land: forward speed = gain · (goal − position)·heading, clamped to ±land_max_speed_mps,
  /// so the vehicle keeps closing on the goal while it descends (not in the seed).
  double land_speed_gain_per_s = 0.5;
  double land_max_speed_mps = 0.3;
};

/// Throws argus::Error (usage) naming the field for a bad value.
void validate(const MissionParams& p);

struct MissionTransition {
  MissionPhase from = MissionPhase::kTakeOff;
  MissionPhase to = MissionPhase::kTakeOff;
  TransitionReason reason = TransitionReason::kReachedCruiseAltitude;
  int64_t stamp_ns = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double distance_to_goal_m = 0.0;  ///< horizontal
};

/// Horizontal distance between the vehicle and the goal [m].
[[nodiscard]] double horizontal_distance_m(const Eigen::Vector3d& position_m, const Goal& goal);

/// Smallest signed angle a − b, in (−π, π] [rad].
[[nodiscard]] double angle_diff_rad(double a_rad, double b_rad);

class Mission {
 public:
  /// Throws argus::Error (usage) for bad params or a non-finite goal.
  Mission(const MissionParams& params, const Goal& goal);

  /// Applies the transitions the view calls for (at most one per call, except a collision
  /// which ends the mission at once) and returns the phase for this frame.
  MissionPhase update(const VehicleView& view);

  /// The command for this frame: the strategy's in kNavigate, the mission's own otherwise.
  [[nodiscard]] Command command(const VehicleView& view, const Command& strategy_command) const;

  [[nodiscard]] MissionPhase phase() const { return phase_; }
  [[nodiscard]] bool finished() const {
    return phase_ == MissionPhase::kDone || phase_ == MissionPhase::kFailed;
  }
  /// The transition made by the last update(), if any.
  [[nodiscard]] const std::optional<MissionTransition>& last_transition() const { return last_; }
  [[nodiscard]] const Goal& goal() const { return goal_; }
  [[nodiscard]] const MissionParams& params() const { return params_; }

 private:
  void go(MissionPhase to, TransitionReason why, const VehicleView& view);

  MissionParams params_;
  Goal goal_;
  MissionPhase phase_ = MissionPhase::kTakeOff;
  std::optional<MissionTransition> last_;
  std::optional<double> takeoff_yaw_rad_;  ///< heading held during take-off
  double land_yaw_rad_ = 0.0;              ///< heading held while landing
};

}  // namespace argus::nav
