#include "services/vehicle_dynamics/core/head_plant.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/core/error.hpp"
#include "common/core/geometry.hpp"

namespace argus::dynamics {

namespace {

using geometry::deg_to_rad;

constexpr double kSnapRad = 1e-12;  // rounding tolerance on positions [rad]

constexpr const char* kJointNames[kHeadJointCount] = {"pan", "tilt", "left_vergence",
                                                      "right_vergence"};

void validate_axis(const LensAxisParams& a, const char* name) {
  const std::string n = std::string("HeadParams.lens.") + name;
  if (!std::isfinite(a.min) || !std::isfinite(a.max) || !(a.min < a.max)) {
    throw usage_error(n + ": range must be finite with min < max");
  }
  if (!std::isfinite(a.max_speed) || a.max_speed <= 0.0) {
    throw usage_error(n + ".max_speed: must be finite and > 0");
  }
  if (!std::isfinite(a.resolution) || a.resolution < 0.0 || a.resolution > a.max - a.min) {
    throw usage_error(n + ".resolution: must be in [0, max - min]");
  }
}

// Largest speed u from which the discrete servo (v changes by at most A = accel·dt per
// step, the position advances by the new v·dt) still stops within `distance`: the braking
// velocities u, u − A, u − 2A, ... (down to the last positive one) cover
// D(u) = A·dt·(m + 1)·(m/2 + f) for u = (m + f)·A, m integer, 0 ≤ f < 1. D is continuous and
// increasing; this is its inverse. Following it lands exactly on the target, the last
// velocity being below A (so stopping from it respects the limit too).
double braking_speed(double distance, double accel, double dt) {
  if (distance <= 0.0) return 0.0;
  if (!std::isfinite(accel)) return distance / dt;
  const double a_step = accel * dt;
  const double e = distance / (a_step * dt);
  double m = std::floor((std::sqrt(8.0 * e + 1.0) - 1.0) / 2.0);
  while ((m + 1.0) * (m + 2.0) / 2.0 <= e) m += 1.0;
  while (m > 0.0 && m * (m + 1.0) / 2.0 > e) m -= 1.0;
  const double f = std::clamp(e / (m + 1.0) - m / 2.0, 0.0, 1.0);
  return (m + f) * a_step;
}

double quantise(double x, const LensAxisParams& a) {
  if (a.resolution <= 0.0) return x;
  const double q = a.min + std::round((x - a.min) / a.resolution) * a.resolution;
  return std::clamp(q, a.min, a.max);
}

double move_towards(double x, double target, double max_step) {
  return x + std::clamp(target - x, -max_step, max_step);
}

bool finite(const LensCommand& c) {
  return std::isfinite(c.zoom_mm) && std::isfinite(c.focus_dioptre) &&
         std::isfinite(c.aperture_f_number);
}

}  // namespace

double focus_distance_m(double focus_dioptre) {
  if (focus_dioptre <= 0.0) return std::numeric_limits<double>::infinity();
  return 1.0 / focus_dioptre;
}

double focus_dioptre_of_distance(double focus_m) {
  return std::isinf(focus_m) || focus_m == 0.0 ? 0.0 : 1.0 / focus_m;
}

void validate(const HeadParams& p) {
  for (int i = 0; i < kHeadJointCount; ++i) {
    const JointLimits& j = p.joints[static_cast<std::size_t>(i)];
    const std::string n = std::string("HeadParams.joints.") + kJointNames[i];
    if (!std::isfinite(j.min_rad) || !std::isfinite(j.max_rad) || !(j.min_rad < j.max_rad)) {
      throw usage_error(n + ": range must be finite with min_rad < max_rad");
    }
    if (!std::isfinite(j.max_speed_rad_s) || j.max_speed_rad_s <= 0.0) {
      throw usage_error(n + ".max_speed_rad_s: must be finite and > 0");
    }
    if (std::isnan(j.max_accel_rad_s2) || j.max_accel_rad_s2 <= 0.0) {
      throw usage_error(n + ".max_accel_rad_s2: must be > 0 (inf allowed)");
    }
  }
  if (!std::isfinite(p.baseline_m) || p.baseline_m <= 0.0) {
    throw usage_error("HeadParams.baseline_m: must be finite and > 0");
  }
  validate_axis(p.lens.zoom_mm, "zoom_mm");
  validate_axis(p.lens.focus_dioptre, "focus_dioptre");
  validate_axis(p.lens.aperture_f_number, "aperture_f_number");
}

LensParams mdof_lens_params() {
  // seed 001 Table 1 (precision, range, velocity).
  LensParams l;
  l.zoom_mm = {.min = 12.5, .max = 75.0, .max_speed = 1.2 * (75.0 - 12.5),
               .resolution = (75.0 - 12.5) / 90000.0};
  l.aperture_f_number = {.min = 1.2, .max = 16.0, .max_speed = 2.2 * (16.0 - 1.2),
                         .resolution = (16.0 - 1.2) / 50000.0};
  l.focus_dioptre = {.min = 0.0, .max = 1.0, .max_speed = 1.2 * 1.0,
                     .resolution = 1.0 / 90000.0};
  return l;
}

HeadParams triclops_head_params() {
  HeadParams p;
  const double pan_tilt_speed = deg_to_rad(180.0), pan_tilt_accel = deg_to_rad(1000.0);
  const double verge_speed = deg_to_rad(360.0), verge_accel = deg_to_rad(2000.0);
  // seed 000 §6: pan ±96.3°, tilt +27.5°/−65.3°, vergence ±44°.
  p.joints[static_cast<std::size_t>(HeadJoint::kPan)] = {deg_to_rad(-96.3), deg_to_rad(96.3),
                                                          pan_tilt_speed, pan_tilt_accel};
  p.joints[static_cast<std::size_t>(HeadJoint::kTilt)] = {deg_to_rad(-65.3), deg_to_rad(27.5),
                                                           pan_tilt_speed, pan_tilt_accel};
  p.joints[static_cast<std::size_t>(HeadJoint::kLeftVergence)] = {
      deg_to_rad(-44.0), deg_to_rad(44.0), verge_speed, verge_accel};
  p.joints[static_cast<std::size_t>(HeadJoint::kRightVergence)] = {
      deg_to_rad(-44.0), deg_to_rad(44.0), verge_speed, verge_accel};
  p.baseline_m = 11.0 * 0.0254;  // seed 000: 11 in between the vergence axes
  p.lens = mdof_lens_params();
  return p;
}

namespace {

HeadState default_state(const HeadParams& p) {
  HeadState s;
  for (int i = 0; i < kHeadJointCount; ++i) {
    const JointLimits& j = p.joints[static_cast<std::size_t>(i)];
    s.joints[static_cast<std::size_t>(i)].position_rad = std::clamp(0.0, j.min_rad, j.max_rad);
  }
  s.lens = {p.lens.zoom_mm.min, p.lens.focus_dioptre.min, p.lens.aperture_f_number.min};
  return s;
}

}  // namespace

HeadPlant::HeadPlant(const HeadParams& params) : HeadPlant(params, [&] {
  validate(params);
  return default_state(params);
}()) {}

HeadPlant::HeadPlant(const HeadParams& params, const HeadState& initial)
    : params_(params), state_(initial) {
  validate(params_);
  for (int i = 0; i < kHeadJointCount; ++i) {
    const JointLimits& l = params_.joints[static_cast<std::size_t>(i)];
    JointState& j = state_.joints[static_cast<std::size_t>(i)];
    if (!std::isfinite(j.position_rad) || j.position_rad < l.min_rad || j.position_rad > l.max_rad ||
        !std::isfinite(j.velocity_rad_s) || std::abs(j.velocity_rad_s) > l.max_speed_rad_s) {
      throw usage_error(std::string("HeadPlant: initial state of joint ") + kJointNames[i] +
                        " outside its limits");
    }
    j.at_limit = j.position_rad == l.min_rad || j.position_rad == l.max_rad;
    joint_cmd_[static_cast<std::size_t>(i)] = {JointMode::kPosition, j.position_rad};
  }
  const LensParams& lp = params_.lens;
  const auto inside = [](double x, const LensAxisParams& a) {
    return std::isfinite(x) && x >= a.min && x <= a.max;
  };
  if (!inside(state_.lens.zoom_mm, lp.zoom_mm) ||
      !inside(state_.lens.focus_dioptre, lp.focus_dioptre) ||
      !inside(state_.lens.aperture_f_number, lp.aperture_f_number)) {
    throw usage_error("HeadPlant: initial lens state outside its ranges");
  }
  lens_cmd_ = {state_.lens.zoom_mm, state_.lens.focus_dioptre, state_.lens.aperture_f_number};
}

JointCommand HeadPlant::clamp_joint_command(int i, const JointCommand& c, bool* clamped) const {
  const JointLimits& l = params_.joints[static_cast<std::size_t>(i)];
  JointCommand o = c;
  if (c.mode == JointMode::kPosition) {
    o.value = std::clamp(c.value, l.min_rad, l.max_rad);
  } else {
    o.value = std::clamp(c.value, -l.max_speed_rad_s, l.max_speed_rad_s);
  }
  if (o.value != c.value) *clamped = true;
  return o;
}

LensCommand HeadPlant::clamp_lens_command(const LensCommand& c, bool* clamped) const {
  const LensParams& lp = params_.lens;
  LensCommand o;
  o.zoom_mm = std::clamp(c.zoom_mm, lp.zoom_mm.min, lp.zoom_mm.max);
  o.focus_dioptre = std::clamp(c.focus_dioptre, lp.focus_dioptre.min, lp.focus_dioptre.max);
  o.aperture_f_number =
      std::clamp(c.aperture_f_number, lp.aperture_f_number.min, lp.aperture_f_number.max);
  if (o.zoom_mm != c.zoom_mm || o.focus_dioptre != c.focus_dioptre ||
      o.aperture_f_number != c.aperture_f_number) {
    *clamped = true;
  }
  // Quantised to the encoder precision of seed 001 Table 1 (not a clamp: not counted).
  o.zoom_mm = quantise(o.zoom_mm, lp.zoom_mm);
  o.focus_dioptre = quantise(o.focus_dioptre, lp.focus_dioptre);
  o.aperture_f_number = quantise(o.aperture_f_number, lp.aperture_f_number);
  return o;
}

CommandOutcome HeadPlant::set_command(const HeadCommand& cmd) {
  for (const JointCommand& j : cmd.joints) {
    if (j.mode != JointMode::kPosition && j.mode != JointMode::kVelocity) {
      ++rejected_;
      return CommandOutcome::kRejectedInvalid;
    }
    if (!std::isfinite(j.value)) {
      ++rejected_;
      return CommandOutcome::kRejectedNonFinite;
    }
  }
  if (!finite(cmd.lens)) {
    ++rejected_;
    return CommandOutcome::kRejectedNonFinite;
  }
  bool clamped = false;
  for (int i = 0; i < kHeadJointCount; ++i) {
    joint_cmd_[static_cast<std::size_t>(i)] =
        clamp_joint_command(i, cmd.joints[static_cast<std::size_t>(i)], &clamped);
  }
  lens_cmd_ = clamp_lens_command(cmd.lens, &clamped);
  if (clamped) ++clamped_;
  return clamped ? CommandOutcome::kClamped : CommandOutcome::kAccepted;
}

CommandOutcome HeadPlant::set_joint_command(HeadJoint joint, const JointCommand& cmd) {
  const int i = static_cast<int>(joint);
  if (i < 0 || i >= kHeadJointCount ||
      (cmd.mode != JointMode::kPosition && cmd.mode != JointMode::kVelocity)) {
    ++rejected_;
    return CommandOutcome::kRejectedInvalid;
  }
  if (!std::isfinite(cmd.value)) {
    ++rejected_;
    return CommandOutcome::kRejectedNonFinite;
  }
  bool clamped = false;
  joint_cmd_[static_cast<std::size_t>(i)] = clamp_joint_command(i, cmd, &clamped);
  if (clamped) ++clamped_;
  return clamped ? CommandOutcome::kClamped : CommandOutcome::kAccepted;
}

CommandOutcome HeadPlant::set_lens_command(const LensCommand& cmd) {
  if (!finite(cmd)) {
    ++rejected_;
    return CommandOutcome::kRejectedNonFinite;
  }
  bool clamped = false;
  lens_cmd_ = clamp_lens_command(cmd, &clamped);
  if (clamped) ++clamped_;
  return clamped ? CommandOutcome::kClamped : CommandOutcome::kAccepted;
}

void HeadPlant::step_joint(int i, double dt) {
  const JointLimits& l = params_.joints[static_cast<std::size_t>(i)];
  const JointCommand& c = joint_cmd_[static_cast<std::size_t>(i)];
  JointState& j = state_.joints[static_cast<std::size_t>(i)];
  const double a = l.max_accel_rad_s2;
  const double q = j.position_rad;

  double v_target = 0.0;
  if (c.mode == JointMode::kPosition) {
    const double e = c.value - q;
    v_target = std::copysign(std::min(l.max_speed_rad_s, braking_speed(std::abs(e), a, dt)), e);
  } else {
    v_target = std::clamp(c.value, -l.max_speed_rad_s, l.max_speed_rad_s);
  }
  // Never faster than what still stops at the limit ahead.
  v_target = std::min(v_target, braking_speed(l.max_rad - q, a, dt));
  v_target = std::max(v_target, -braking_speed(q - l.min_rad, a, dt));

  double v = v_target;
  if (std::isfinite(a)) v = j.velocity_rad_s + std::clamp(v_target - j.velocity_rad_s, -a * dt, a * dt);
  v = std::clamp(v, -l.max_speed_rad_s, l.max_speed_rad_s);
  double q_new = q + v * dt;
  // Position mode: snap onto the target once within rounding of it (the velocity, at most
  // one acceleration step, is braked to 0 on the next step).
  if (c.mode == JointMode::kPosition && std::abs(c.value - q_new) <= kSnapRad) q_new = c.value;
  // Limits: the braking speed keeps q inside, up to rounding, which lands on the limit.
  // Beyond rounding (only possible from an initial velocity that cannot be braked in time)
  // the limit is a hard stop.
  if (q_new >= l.max_rad) {
    if (q_new - l.max_rad > kSnapRad) v = 0.0;
    q_new = l.max_rad;
  } else if (q_new <= l.min_rad) {
    if (l.min_rad - q_new > kSnapRad) v = 0.0;
    q_new = l.min_rad;
  }
  j.position_rad = q_new;
  j.velocity_rad_s = v;
  j.at_limit = q_new == l.min_rad || q_new == l.max_rad;
}

void HeadPlant::step(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    ++invalid_dt_;
    return;
  }
  for (int i = 0; i < kHeadJointCount; ++i) step_joint(i, dt_s);
  const LensParams& lp = params_.lens;
  LensState& s = state_.lens;
  s.zoom_mm = move_towards(s.zoom_mm, lens_cmd_.zoom_mm, lp.zoom_mm.max_speed * dt_s);
  s.focus_dioptre =
      move_towards(s.focus_dioptre, lens_cmd_.focus_dioptre, lp.focus_dioptre.max_speed * dt_s);
  s.aperture_f_number = move_towards(s.aperture_f_number, lens_cmd_.aperture_f_number,
                                     lp.aperture_f_number.max_speed * dt_s);
}

}  // namespace argus::dynamics
