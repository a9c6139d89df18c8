#include "common/kinematics/pan_tilt_head.hpp"

#include <cmath>

namespace argus::kinematics {
namespace {

// Eye frame (x forward, y left, z up) → optical frame (x right, y down, z forward).
Eigen::Matrix3d R_eye_optical() {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();  // optical x = right = −y
  R.col(1) = -Eigen::Vector3d::UnitZ();  // optical y = down = −z
  R.col(2) = Eigen::Vector3d::UnitX();   // optical z = forward = x
  return R;
}

Eigen::Isometry3d neck_in_base(const PanTiltHeadGeometry& g, const HeadAngles& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(q.pan_rad, Eigen::Vector3d::UnitZ()));
  T.translate(Eigen::Vector3d(0, 0, g.tilt_height_m));
  T.rotate(Eigen::AngleAxisd(-q.tilt_rad, Eigen::Vector3d::UnitY()));  // tilt > 0 looks up
  return T;
}

Eigen::Isometry3d eye_camera(const Eigen::Isometry3d& T_world_neck, const PanTiltHeadGeometry& g,
                             double side, double yaw_rad) {
  Eigen::Isometry3d T = T_world_neck;
  T.translate(Eigen::Vector3d(g.eye_forward_m, side * g.baseline_m / 2, 0));
  T.rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  T.rotate(R_eye_optical());
  return T;
}

}  // namespace

PanTiltHeadGeometry pan_tilt_head_at(const Eigen::Vector3d& base_m, double yaw_rad, double baseline_m,
                                     double tilt_height_m, double eye_forward_m) {
  PanTiltHeadGeometry g;
  g.T_world_base = Eigen::Isometry3d::Identity();
  g.T_world_base.translate(base_m);
  g.T_world_base.rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  g.baseline_m = baseline_m;
  g.tilt_height_m = tilt_height_m;
  g.eye_forward_m = eye_forward_m;
  return g;
}

EyePoses eye_poses(const PanTiltHeadGeometry& g, const HeadAngles& q) {
  EyePoses e;
  e.T_world_neck = g.T_world_base * neck_in_base(g, q);
  e.T_world_left_camera = eye_camera(e.T_world_neck, g, +1.0, -q.vergence_left_rad);
  e.T_world_right_camera = eye_camera(e.T_world_neck, g, -1.0, +q.vergence_right_rad);
  return e;
}

Eigen::Vector3d cyclopean_position(const PanTiltHeadGeometry& g, const HeadAngles& q) {
  return g.T_world_base * neck_in_base(g, q) * Eigen::Vector3d(g.eye_forward_m, 0, 0);
}

bool look_at(const PanTiltHeadGeometry& g, const Eigen::Vector3d& target_world, HeadAngles& q) {
  if (!target_world.allFinite()) return false;
  // In the base frame. The cyclopean eye lies on the neck's x axis, so the neck axis through
  // it points at the target exactly when pan and tilt point the axis from the tilt joint
  // (0, 0, tilt_height) at the target: closed form, no iteration.
  const Eigen::Vector3d p = g.T_world_base.inverse() * target_world;
  const double rho = std::hypot(p.x(), p.y());
  const double dz = p.z() - g.tilt_height_m;
  const double dist_from_tilt = std::hypot(rho, dz);
  const double depth = dist_from_tilt - g.eye_forward_m;  // cyclopean eye to target
  if (depth <= 1e-9 || rho < 1e-12) return false;
  q.pan_rad = std::atan2(p.y(), p.x());
  q.tilt_rad = std::atan2(dz, rho);
  // Symmetric vergence: each eye b/2 off the axis turns inwards by atan(b/2 / depth).
  const double v = std::atan2(g.baseline_m / 2, depth);
  q.vergence_left_rad = v;
  q.vergence_right_rad = v;
  return true;
}

bool fixation_point(const EyePoses& eyes, Eigen::Vector3d& point_world, double* gap_m) {
  // Closest points of the lines o1 + s d1 and o2 + t d2 (the optical z axes).
  const Eigen::Vector3d o1 = eyes.T_world_left_camera.translation();
  const Eigen::Vector3d o2 = eyes.T_world_right_camera.translation();
  const Eigen::Vector3d d1 = eyes.T_world_left_camera.linear().col(2);
  const Eigen::Vector3d d2 = eyes.T_world_right_camera.linear().col(2);
  const Eigen::Vector3d w = o1 - o2;
  const double b = d1.dot(d2), d = d1.dot(w), e = d2.dot(w);
  const double den = 1.0 - b * b;
  if (den < 1e-12) return false;  // parallel
  const double s = (b * e - d) / den;
  const double t = (e - b * d) / den;
  if (s <= 0 || t <= 0) return false;  // behind an eye: the axes diverge
  const Eigen::Vector3d p1 = o1 + s * d1, p2 = o2 + t * d2;
  point_world = (p1 + p2) / 2;
  if (gap_m != nullptr) *gap_m = (p1 - p2).norm();
  return true;
}

}  // namespace argus::kinematics
