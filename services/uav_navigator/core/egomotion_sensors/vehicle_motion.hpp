#pragma once
// The camera's own motion from the vehicle state, and the ranges of seed 000 eq. (20) given
// that motion.
//
// Why (a departure from seed 000 §5, where (ω, t) come from the flow alone). Measured in the
// rendered OBSTACLE_COURSE (strategy_test.cpp, nav_closed_loop_test EgomotionSensors.*): at the
// seed 002 cruise of 1 m/s and 25 Hz the camera moves 4 cm per frame, and the linear method
// of eqs. (12)-(19) over a 60° view mixes about 5° of translation direction into the
// rotation; eq. (20) then gives ranges 2-3x too short and every sensor reads near (every
// direction vetoed). The seed's vehicle knew its odometry, and argus-nav gets the vehicle
// state (attitude and velocity) with the exact stamp of every frame, so when
// EgomotionSensorsParams::motion_from_vehicle_state is set the ω and t of eq. (11) are taken
// from it; the seed's estimate is still made and reported (Diagnostics::seed_*).
//
// Frames: camera x right, y down, z forward (the seed's "global coordinate system"); the
// camera sits on the body x axis, pitched down by ForwardCamera::pitch_down_rad. Vehicle
// frames as core/types.hpp (world z up, body x forward, y left, z up).

#include <Eigen/Core>

#include <span>
#include <vector>

#include "services/uav_navigator/core/types.hpp"

namespace argus::nav::ego {

/// Rigid motion of the camera between two frames, in the camera frame of the first.
struct CameraMotion {
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();   ///< ω of eq. (11)
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  ///< t of eq. (11) [m/s]
  /// The level frame of sensors.hpp (z horizontal along the heading, y down) <- the first
  /// camera, with the vehicle's roll and pitch compensated. Why: sensors.hpp levels by the
  /// mounting pitch only; in closed loop at 1 m/s the vehicle pitches nose-down by a few
  /// degrees, and the downward sensor then read the ground 20-25 % too near (1.2 m at 1.6 m,
  /// measured), so Table 4 kept climbing (to 5.3 m, under 6 m walls).
  Eigen::Matrix3d level_from_camera = Eigen::Matrix3d::Identity();
};

/// Rotation body <- camera for a camera on the body x axis pitched down by `pitch_down_rad`.
[[nodiscard]] Eigen::Matrix3d body_from_camera(double pitch_down_rad);

/// Rotation world <- body of a view (Z-Y-X Euler angles, as the simulator).
[[nodiscard]] Eigen::Matrix3d world_from_body(const VehicleView& view);

/// Rotation level <- camera (see CameraMotion) for the attitude of `view`.
[[nodiscard]] Eigen::Matrix3d level_from_camera(const VehicleView& view,
                                                const ForwardCamera& camera);

/// The camera motion from view `from` to view `to` (to.stamp_ns > from.stamp_ns): ω from the
/// relative attitude over the interval, t from the mean of the two world velocities plus
/// the lever arm of the camera mount (ω × mount), both in `from`'s camera frame; the level
/// frame of `from`.
[[nodiscard]] CameraMotion camera_motion(const VehicleView& from, const VehicleView& to,
                                         const ForwardCamera& camera);

/// seed 000 eq. (20) with a known motion: range along the ray [m]
///   Z = ‖t‖·(1 − (u·t̂)²) / (−(u̇ + ω×u)·t̂)
/// for each unit ray u and its flow u̇ [rad/s] (camera frame). NaN where it is undefined:
/// zero speed, a ray within `min_angle_to_foe_rad` of the focus of expansion (1 − (u·t̂)² → 0:
/// no parallax), or a non-positive denominator (flow against the translation).
[[nodiscard]] std::vector<double> ranges_given_motion_m(std::span<const Eigen::Vector3d> u,
                                                        std::span<const Eigen::Vector3d> u_dot,
                                                        const CameraMotion& motion,
                                                        double min_angle_to_foe_rad);

/// The motion constraint of seed 000 §4 when the camera motion is known. Departure: the seed
/// approximates the projected camera motion by a 2-D similarity (eq. (7)), which holds for
/// small translations; at 1 m/s among obstacles 1-5 m away the parallax of static points
/// spreads their eq. (8) residuals as wide as an independently moving object's (the crossing
/// object of the obstacle course came out static or outlier, measured). With ω and t known
/// the exact constraint is the
/// epipolar one: the derotated flow w = u̇ + ω×u of a static point points away from the focus
/// of expansion, along −(t̂ − (u·t̂)u), whatever its depth. Residual [rad/s]: the part of w
/// across that direction plus any part towards the FOE (negative depth); within
/// `min_angle_to_foe_rad` of the FOE, where the direction is undefined, all of |w|; with zero
/// speed, |w| (a static scene shows no derotated flow). The thresholds k1, k2 of §4 are then
/// found on these residuals as on the seed's (estimation::separate_by_residuals).
[[nodiscard]] std::vector<double> epipolar_residuals_rad_s(std::span<const Eigen::Vector3d> u,
                                                           std::span<const Eigen::Vector3d> u_dot,
                                                           const CameraMotion& motion,
                                                           double min_angle_to_foe_rad);

}  // namespace argus::nav::ego
