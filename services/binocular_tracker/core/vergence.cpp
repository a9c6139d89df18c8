#include "services/binocular_tracker/core/vergence.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "common/core/error.hpp"

namespace argus::gaze {

namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw usage_error(std::string("VergenceParams.") + field + ": " + rule);
}

Scalar fail(Status s) { return {s, 0.0}; }

}  // namespace

void validate(const VergenceParams& p) {
  require(std::isfinite(p.position_gain_per_s) && p.position_gain_per_s >= 0.0,
          "position_gain_per_s", "must be finite and >= 0");
  require(p.correlation_every_n_frames >= 1, "correlation_every_n_frames", "must be >= 1");
  require(std::isfinite(p.min_flow_disparity_px_s) && p.min_flow_disparity_px_s > 0.0,
          "min_flow_disparity_px_s", "must be finite and > 0");
}

Scalar vergence_rate_rad_s(double flow_disparity_x_px_s, double focal_px) {
  if (!std::isfinite(flow_disparity_x_px_s) || !std::isfinite(focal_px)) {
    return fail(Status::kNonFinite);
  }
  if (!(focal_px > 0.0)) return fail(Status::kDegenerate);
  return {Status::kOk, flow_disparity_x_px_s / (2.0 * focal_px)};  // seed 001 eq. (9)
}

Scalar vergence_rate_command_rad_s(double flow_disparity_x_px_s, double left_error_x_px,
                                   double right_error_x_px, double focal_px,
                                   const VergenceParams& params) {
  const Scalar flow = vergence_rate_rad_s(flow_disparity_x_px_s, focal_px);
  if (!flow.ok()) return flow;
  if (!std::isfinite(left_error_x_px) || !std::isfinite(right_error_x_px)) {
    return fail(Status::kNonFinite);
  }
  // Half the angular disparity per eye: positive when the target is nearer than the fixation
  // point (right of centre in the left eye, left of centre in the right eye).
  const double half_disparity_rad =
      0.5 * (std::atan(left_error_x_px / focal_px) - std::atan(right_error_x_px / focal_px));
  return {Status::kOk, flow.value + params.position_gain_per_s * half_disparity_rad};
}

Scalar time_to_contact_s(double flow_disparity_x_px_s, double vergence_rad, double focal_px,
                         const VergenceParams& params) {
  if (!std::isfinite(flow_disparity_x_px_s) || !std::isfinite(vergence_rad) ||
      !std::isfinite(focal_px)) {
    return fail(Status::kNonFinite);
  }
  if (!(focal_px > 0.0) || !(vergence_rad > 0.0) || !(vergence_rad < std::numbers::pi / 2)) {
    return fail(Status::kDegenerate);
  }
  if (std::fabs(flow_disparity_x_px_s) < params.min_flow_disparity_px_s) {
    return fail(Status::kDegenerate);
  }
  // seed 001 eq. (5) with sin 2θ = sin(π − 2v) = sin 2v.
  return {Status::kOk, focal_px * std::sin(2.0 * vergence_rad) / flow_disparity_x_px_s};
}

Status target_vergence(const VergenceAngles& joints, double left_error_x_px,
                       double right_error_x_px, double focal_px, VergenceAngles* target) {
  if (!std::isfinite(joints.left_rad) || !std::isfinite(joints.right_rad) ||
      !std::isfinite(left_error_x_px) || !std::isfinite(right_error_x_px) ||
      !std::isfinite(focal_px)) {
    return Status::kNonFinite;
  }
  if (!(focal_px > 0.0)) return Status::kDegenerate;
  target->left_rad = joints.left_rad + std::atan(left_error_x_px / focal_px);
  target->right_rad = joints.right_rad - std::atan(right_error_x_px / focal_px);
  return Status::kOk;
}

VergenceDepth triangulate_vergence(double baseline_m, const VergenceAngles& v) {
  VergenceDepth out;
  if (!std::isfinite(baseline_m) || !std::isfinite(v.left_rad) || !std::isfinite(v.right_rad)) {
    out.status = Status::kNonFinite;
    return out;
  }
  constexpr double kHalfPi = std::numbers::pi / 2;
  if (!(baseline_m > 0.0) || !(std::fabs(v.left_rad) < kHalfPi) ||
      !(std::fabs(v.right_rad) < kHalfPi)) {
    out.status = Status::kDegenerate;
    return out;
  }
  const double tl = std::tan(v.left_rad), tr = std::tan(v.right_rad);
  const double sum = tl + tr;
  if (!(sum > 1e-9)) {  // parallel or diverging rays: no fixation point in front
    out.status = Status::kDegenerate;
    return out;
  }
  const double depth = baseline_m / sum;  // seed 001 eq. (21) with tan θ = 1 / tan v
  out.status = Status::kOk;
  out.depth_m = depth;
  out.left_range_m = depth / std::cos(v.left_rad);    // seed 001 eq. (22), sin θ = cos v
  out.right_range_m = depth / std::cos(v.right_rad);  // seed 001 eq. (22)
  out.point_m = {depth, baseline_m / 2 - depth * tl};
  return out;
}

}  // namespace argus::gaze
