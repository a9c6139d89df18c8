#pragma once
// Saccade planning of seed 001 §2.2: "moving neck and eyes in order to achieve symmetric
// vergence and having the cyclopean eye looking forward to the target. Saccade motion is
// performed by means of position control of all degrees of freedom involved." The angles come
// from kinematics::look_at (exact for the pan/tilt/vergence head); the command is a position
// command on all four joints of the head plant (dynamics::HeadCommand).
//
// Lead: the target keeps moving while the head turns, and no vision is used during the
// saccade (§2.2, §2.4). The plan aims at where the target will be when the saccade ends:
// the aim point is moved by the target's velocity times the predicted saccade duration, a
// few fixed-point iterations (duration depends on the aim, the aim on the duration).
//
// Predicted duration: each joint is taken as a minimum-time rest-to-rest move under its speed
// and acceleration limits (trapezoidal or triangular profile); the saccade lasts as long as
// its slowest joint (§2.2 constraint 3: "all the joint motions simultaneously").

#include <Eigen/Core>

#include "common/kinematics/pan_tilt_head.hpp"
#include "services/binocular_tracker/core/status.hpp"
#include "services/vehicle_dynamics/core/head_plant.hpp"

namespace argus::gaze {

struct SaccadeParams {
  /// Height above the ground plane [m] of the point to look at on a target given by its
  /// ground position (seed 001 §2.1 gives the blob's foot point; the head should fixate the
  /// body). Chosen: 1.0 m, the chest of a walking adult. >= 0.
  double aim_height_m = 1.0;
  /// Fixed-point iterations of the lead (0: aim at the current position). 0..10.
  int lead_iterations = 3;
  /// The saccade is complete when every joint is within this of its target [rad] ... > 0.
  double settle_tolerance_rad = 0.002;
  /// ... and moves slower than this [rad/s] (at rest: vision is usable again). > 0.
  double settle_speed_rad_s = 0.05;
};

/// Throws argus::Error (usage) naming the field.
void validate(const SaccadeParams& p);

struct SaccadePlan {
  /// kOk; kNonFinite (a NaN target, velocity or head state); kDegenerate (the target is at
  /// the cyclopean eye: look_at has no solution); kOutOfRange: the angles were clamped to
  /// the joint limits - the command is valid (it goes as far as the head can) but the
  /// cyclopean eye will not look at the target.
  Status status = Status::kDegenerate;
  kinematics::HeadAngles angles;  ///< targets, within the joint limits
  dynamics::HeadCommand command;  ///< position mode on all joints; lens untouched (defaults)
  Eigen::Vector3d aim_world = Eigen::Vector3d::Zero();  ///< the (led) point looked at [m]
  double duration_s = 0.0;        ///< predicted saccade duration [s]
  [[nodiscard]] bool usable() const {
    return status == Status::kOk || status == Status::kOutOfRange;
  }
};

/// Minimum time [s] of a rest-to-rest move of `distance_rad` under `limits` (speed, and
/// acceleration unless +inf). 0 for a zero distance; +inf never (limits are validated).
[[nodiscard]] double min_move_time_s(double distance_rad, const dynamics::JointLimits& limits);

/// Plan to look at a moving point: `target_world` [m] moving at `velocity_world` [m/s]
/// (zero for a still target), from the head's current state.
[[nodiscard]] SaccadePlan plan_saccade_to_point(const kinematics::PanTiltHeadGeometry& geometry,
                                                const dynamics::HeadParams& head,
                                                const dynamics::HeadState& state,
                                                const Eigen::Vector3d& target_world,
                                                const Eigen::Vector3d& velocity_world,
                                                const SaccadeParams& params);

/// Plan from the surveillance tracker's ground position [m] and ground velocity [m/s] of the
/// intruder (common 2D world frame = the world's x, y; ground at z = 0), aiming
/// params.aim_height_m above it.
[[nodiscard]] SaccadePlan plan_saccade_to_ground(const kinematics::PanTiltHeadGeometry& geometry,
                                                 const dynamics::HeadParams& head,
                                                 const dynamics::HeadState& state,
                                                 const Eigen::Vector2d& ground_m,
                                                 const Eigen::Vector2d& ground_velocity_mps,
                                                 const SaccadeParams& params);

/// True when every joint is within settle_tolerance_rad of `angles` and slower than
/// settle_speed_rad_s. False for a non-finite state.
[[nodiscard]] bool saccade_complete(const dynamics::HeadState& state,
                                    const kinematics::HeadAngles& angles,
                                    const SaccadeParams& params);

/// The head's joint angles as kinematics::HeadAngles.
[[nodiscard]] kinematics::HeadAngles head_angles(const dynamics::HeadState& state);

}  // namespace argus::gaze
