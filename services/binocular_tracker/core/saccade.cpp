#include "services/binocular_tracker/core/saccade.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "common/core/error.hpp"

namespace argus::gaze {

namespace {

using dynamics::HeadJoint;

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw usage_error(std::string("SaccadeParams.") + field + ": " + rule);
}

std::size_t idx(HeadJoint j) { return static_cast<std::size_t>(j); }

std::array<double, dynamics::kHeadJointCount> as_array(const kinematics::HeadAngles& q) {
  return {q.pan_rad, q.tilt_rad, q.vergence_left_rad, q.vergence_right_rad};
}

kinematics::HeadAngles from_array(const std::array<double, dynamics::kHeadJointCount>& a) {
  return {.pan_rad = a[0], .tilt_rad = a[1], .vergence_left_rad = a[2], .vergence_right_rad = a[3]};
}

bool finite_state(const dynamics::HeadState& s) {
  return std::all_of(s.joints.begin(), s.joints.end(), [](const dynamics::JointState& j) {
    return std::isfinite(j.position_rad) && std::isfinite(j.velocity_rad_s);
  });
}

}  // namespace

void validate(const SaccadeParams& p) {
  require(std::isfinite(p.aim_height_m) && p.aim_height_m >= 0.0, "aim_height_m",
          "must be finite and >= 0");
  require(p.lead_iterations >= 0 && p.lead_iterations <= 10, "lead_iterations",
          "must be in [0, 10]");
  require(std::isfinite(p.settle_tolerance_rad) && p.settle_tolerance_rad > 0.0,
          "settle_tolerance_rad", "must be finite and > 0");
  require(std::isfinite(p.settle_speed_rad_s) && p.settle_speed_rad_s > 0.0,
          "settle_speed_rad_s", "must be finite and > 0");
}

kinematics::HeadAngles head_angles(const dynamics::HeadState& state) {
  return {.pan_rad = state.joints[idx(HeadJoint::kPan)].position_rad,
          .tilt_rad = state.joints[idx(HeadJoint::kTilt)].position_rad,
          .vergence_left_rad = state.joints[idx(HeadJoint::kLeftVergence)].position_rad,
          .vergence_right_rad = state.joints[idx(HeadJoint::kRightVergence)].position_rad};
}

double min_move_time_s(double distance_rad, const dynamics::JointLimits& limits) {
  const double d = std::fabs(distance_rad);
  if (!(d > 0.0)) return 0.0;
  const double v = limits.max_speed_rad_s, a = limits.max_accel_rad_s2;
  if (!std::isfinite(a)) return d / v;
  if (d >= v * v / a) return d / v + v / a;  // trapezoid: accelerate, cruise, brake
  return 2.0 * std::sqrt(d / a);             // triangle: never reaches the speed limit
}

SaccadePlan plan_saccade_to_point(const kinematics::PanTiltHeadGeometry& geometry,
                                  const dynamics::HeadParams& head,
                                  const dynamics::HeadState& state,
                                  const Eigen::Vector3d& target_world,
                                  const Eigen::Vector3d& velocity_world,
                                  const SaccadeParams& params) {
  SaccadePlan plan;
  if (!target_world.allFinite() || !velocity_world.allFinite() || !finite_state(state)) {
    plan.status = Status::kNonFinite;
    return plan;
  }
  const std::array<double, dynamics::kHeadJointCount> from = as_array(head_angles(state));
  double duration = 0.0;
  kinematics::HeadAngles q = head_angles(state);
  std::array<double, dynamics::kHeadJointCount> clamped{};
  bool was_clamped = false;
  Eigen::Vector3d aim = target_world;
  for (int it = 0; it <= params.lead_iterations; ++it) {
    aim = target_world + duration * velocity_world;  // where the target is when we arrive
    if (!kinematics::look_at(geometry, aim, q)) {
      plan.status = Status::kDegenerate;
      return plan;
    }
    const std::array<double, dynamics::kHeadJointCount> to = as_array(q);
    was_clamped = false;
    duration = 0.0;
    for (std::size_t j = 0; j < to.size(); ++j) {
      const dynamics::JointLimits& lim = head.joints[j];
      clamped[j] = std::clamp(to[j], lim.min_rad, lim.max_rad);
      was_clamped = was_clamped || clamped[j] != to[j];
      duration = std::max(duration, min_move_time_s(clamped[j] - from[j], lim));
    }
  }
  plan.status = was_clamped ? Status::kOutOfRange : Status::kOk;
  plan.angles = from_array(clamped);
  plan.aim_world = aim;
  plan.duration_s = duration;
  for (std::size_t j = 0; j < clamped.size(); ++j) {
    plan.command.joints[j] = {dynamics::JointMode::kPosition, clamped[j]};
  }
  return plan;
}

SaccadePlan plan_saccade_to_ground(const kinematics::PanTiltHeadGeometry& geometry,
                                   const dynamics::HeadParams& head,
                                   const dynamics::HeadState& state,
                                   const Eigen::Vector2d& ground_m,
                                   const Eigen::Vector2d& ground_velocity_mps,
                                   const SaccadeParams& params) {
  const Eigen::Vector3d target(ground_m.x(), ground_m.y(), params.aim_height_m);
  const Eigen::Vector3d velocity(ground_velocity_mps.x(), ground_velocity_mps.y(), 0.0);
  return plan_saccade_to_point(geometry, head, state, target, velocity, params);
}

bool saccade_complete(const dynamics::HeadState& state, const kinematics::HeadAngles& angles,
                      const SaccadeParams& params) {
  if (!finite_state(state)) return false;
  const std::array<double, dynamics::kHeadJointCount> to = as_array(angles);
  for (std::size_t j = 0; j < to.size(); ++j) {
    const dynamics::JointState& s = state.joints[j];
    if (!(std::fabs(s.position_rad - to[j]) <= params.settle_tolerance_rad)) return false;
    if (!(std::fabs(s.velocity_rad_s) <= params.settle_speed_rad_s)) return false;
  }
  return true;
}

}  // namespace argus::gaze
