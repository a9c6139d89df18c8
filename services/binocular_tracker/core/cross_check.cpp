#include "services/binocular_tracker/core/cross_check.hpp"

#include <cmath>

#include "common/core/error.hpp"

namespace argus::gaze {

void validate(const CrossCheckParams& p) {
  if (!(std::isfinite(p.max_distance_m) && p.max_distance_m > 0.0)) {
    throw usage_error("CrossCheckParams.max_distance_m: must be finite and > 0");
  }
  if (p.min_consecutive < 1) throw usage_error("CrossCheckParams.min_consecutive: must be >= 1");
}

CrossCheckResult cross_check(const Eigen::Vector3d& head_target_world_m,
                             const Eigen::Vector2d& surveillance_ground_m, double max_distance_m) {
  CrossCheckResult out;
  if (!head_target_world_m.allFinite() || !surveillance_ground_m.allFinite()) return out;
  out.status = Status::kOk;
  out.distance_m = (head_target_world_m.head<2>() - surveillance_ground_m).norm();
  out.disagree = out.distance_m > max_distance_m;
  return out;
}

CrossChecker::CrossChecker(const CrossCheckParams& params) : params_(params) { validate(params); }

CrossCheckResult CrossChecker::check(const Eigen::Vector3d& head_target_world_m,
                                     const Eigen::Vector2d& surveillance_ground_m) {
  const CrossCheckResult r =
      cross_check(head_target_world_m, surveillance_ground_m, params_.max_distance_m);
  if (r.status == Status::kOk) run_ = r.disagree ? run_ + 1 : 0;
  return r;
}

}  // namespace argus::gaze
