#include "services/uav_navigator/core/egomotion_sensors/vehicle_motion.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/core/geometry.hpp"

namespace argus::nav::ego {

Eigen::Matrix3d body_from_camera(double pitch_down_rad) {
  const double c = std::cos(pitch_down_rad), s = std::sin(pitch_down_rad);
  Eigen::Matrix3d R;
  // Columns: the camera x (right = body −y), y (down, tilted back by the pitch) and z
  // (optical axis: body x tilted down) axes in the body frame.
  R.col(0) = Eigen::Vector3d(0.0, -1.0, 0.0);
  R.col(1) = Eigen::Vector3d(-s, 0.0, -c);
  R.col(2) = Eigen::Vector3d(c, 0.0, -s);
  return R;
}

Eigen::Matrix3d world_from_body(const VehicleView& view) {
  return geometry::quaternion_from_rpy(view.roll_rad, view.pitch_rad, view.yaw_rad)
      .toRotationMatrix();
}

Eigen::Matrix3d level_from_camera(const VehicleView& view, const ForwardCamera& camera) {
  const double c = std::cos(view.yaw_rad), s = std::sin(view.yaw_rad);
  Eigen::Matrix3d level_from_world;
  level_from_world.row(0) = Eigen::Vector3d(s, -c, 0.0);  // right of the heading
  level_from_world.row(1) = Eigen::Vector3d(0.0, 0.0, -1.0);  // down
  level_from_world.row(2) = Eigen::Vector3d(c, s, 0.0);   // along the heading
  return level_from_world * world_from_body(view) * body_from_camera(camera.pitch_down_rad);
}

CameraMotion camera_motion(const VehicleView& from, const VehicleView& to,
                           const ForwardCamera& camera) {
  CameraMotion m;
  m.level_from_camera = level_from_camera(from, camera);
  const double dt_s = static_cast<double>(to.stamp_ns - from.stamp_ns) * 1e-9;
  if (!(dt_s > 0.0)) return m;
  const Eigen::Matrix3d R_bc = body_from_camera(camera.pitch_down_rad);
  const Eigen::Matrix3d R_wb0 = world_from_body(from);
  const Eigen::Matrix3d R_wb1 = world_from_body(to);
  // Body rotation over the interval, expressed in the first body frame.
  const Eigen::AngleAxisd rel(R_wb0.transpose() * R_wb1);
  const Eigen::Vector3d omega_body = rel.axis() * (rel.angle() / dt_s);
  const Eigen::Vector3d v_world = 0.5 * (from.velocity_world_mps + to.velocity_world_mps);
  const Eigen::Vector3d lever_body(camera.mount_forward_m, 0.0, 0.0);
  const Eigen::Vector3d v_body = R_wb0.transpose() * v_world + omega_body.cross(lever_body);
  m.omega_rad_s = R_bc.transpose() * omega_body;
  m.velocity_mps = R_bc.transpose() * v_body;
  return m;
}

std::vector<double> ranges_given_motion_m(std::span<const Eigen::Vector3d> u,
                                          std::span<const Eigen::Vector3d> u_dot,
                                          const CameraMotion& motion,
                                          double min_angle_to_foe_rad) {
  const std::size_t n = std::min(u.size(), u_dot.size());
  std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
  const double speed = motion.velocity_mps.norm();
  if (!(speed > 0.0) || !std::isfinite(speed)) return out;
  const Eigen::Vector3d t = motion.velocity_mps / speed;
  const double min_sin2 = std::pow(std::sin(min_angle_to_foe_rad), 2);
  for (std::size_t i = 0; i < n; ++i) {
    const double ut = u[i].dot(t);
    const double num = 1.0 - ut * ut;
    const double den = -(u_dot[i] + motion.omega_rad_s.cross(u[i])).dot(t);
    if (num > min_sin2 && den > 0.0) out[i] = speed * num / den;
  }
  return out;
}

std::vector<double> epipolar_residuals_rad_s(std::span<const Eigen::Vector3d> u,
                                             std::span<const Eigen::Vector3d> u_dot,
                                             const CameraMotion& motion,
                                             double min_angle_to_foe_rad) {
  const std::size_t n = std::min(u.size(), u_dot.size());
  std::vector<double> out(n, 0.0);
  const double speed = motion.velocity_mps.norm();
  const bool moving = speed > 0.0 && std::isfinite(speed);
  const Eigen::Vector3d t = moving ? Eigen::Vector3d(motion.velocity_mps / speed) : Eigen::Vector3d::Zero();
  const double min_sin = std::sin(min_angle_to_foe_rad);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d w = u_dot[i] + motion.omega_rad_s.cross(u[i]);
    const Eigen::Vector3d e = t - u[i].dot(t) * u[i];  // towards the FOE, tangent at u, |e| = sin(angle)
    const double e_norm = e.norm();
    if (!moving || !(e_norm > min_sin)) {
      out[i] = w.norm();
      continue;
    }
    const Eigen::Vector3d e_hat = e / e_norm;
    const double along = w.dot(e_hat);  // < 0 for a static point (away from the FOE)
    out[i] = (w - along * e_hat).norm() + std::max(0.0, along);
  }
  return out;
}

}  // namespace argus::nav::ego
