#pragma once
// Shared by the gaze core tests: the default head geometry and pinhole projection through the
// head kinematics (the ground truth every closed-form check is made against).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/kinematics/pan_tilt_head.hpp"
#include "services/binocular_tracker/core/pursuit.hpp"

namespace argus::gaze::test {

/// 640 px wide at the 60° horizontal field of view of the repo's cameras: f = 320 / tan 30°.
inline constexpr double kFocalPx = 554.2562584220407;

/// The TRICLOPS-like head: 11 in baseline, tilt axis 1.5 m above the ground, eyes 5 cm ahead.
inline kinematics::PanTiltHeadGeometry head_geometry() {
  kinematics::PanTiltHeadGeometry g;
  g.T_world_base = Eigen::Isometry3d::Identity();
  g.T_world_base.translate(Eigen::Vector3d(0.0, 0.0, 1.5));
  g.baseline_m = 0.2794;
  g.tilt_height_m = 0.1;
  g.eye_forward_m = 0.05;
  return g;
}

/// Pixel offset from the principal point of a world point in one eye (optical z forward).
inline Eigen::Vector2d project(const kinematics::PanTiltHeadGeometry& g,
                               const kinematics::HeadAngles& q, Eye eye,
                               const Eigen::Vector3d& p_world, double f_px = kFocalPx) {
  const kinematics::EyePoses poses = kinematics::eye_poses(g, q);
  const Eigen::Isometry3d& T = eye == Eye::kLeft ? poses.T_world_left_camera : poses.T_world_right_camera;
  const Eigen::Vector3d p = T.inverse() * p_world;
  return {f_px * p.x() / p.z(), f_px * p.y() / p.z()};
}

}  // namespace argus::gaze::test
