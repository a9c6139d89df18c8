#pragma once
// Cross-check of seed 001 §2.1: "During tracking by the binocular system the target position is
// cross-checked with the ground plane position estimated based on the static camera images.
// Since both motions and positions have to be coherent, the probability of having the active
// system tracking a different object is small."
//
// The head's target (the vergence fixation point, world frame [m]) is compared with the
// surveillance tracker's ground position of the same intruder (common 2D world frame = world
// x, y) at the same stamp (the node matches stamps). Only the horizontal distance counts: the
// head looks at the body, the surveillance tracker gives the foot point.

#include <cstdint>

#include <Eigen/Core>

#include "services/binocular_tracker/core/status.hpp"

namespace argus::gaze {

struct CrossCheckParams {
  /// Horizontal distance [m] beyond which the two positions disagree. Chosen: 1.5 m; the
  /// seed warns that the ground-plane position of a tall target carries "considerable error"
  /// (a person's height seen from a camera a few metres up shifts the foot point by ~1 m).
  /// > 0.
  double max_distance_m = 1.5;
  /// A disagreement is flagged after this many consecutive disagreeing checks (one bad
  /// surveillance frame does not make the head re-acquire). >= 1.
  int min_consecutive = 3;
};

void validate(const CrossCheckParams& p);

struct CrossCheckResult {
  Status status = Status::kNonFinite;  ///< kOk or kNonFinite (a NaN position: not compared)
  double distance_m = 0.0;             ///< horizontal distance [m]
  bool disagree = false;               ///< distance_m > max_distance_m
};

/// One comparison.
[[nodiscard]] CrossCheckResult cross_check(const Eigen::Vector3d& head_target_world_m,
                                           const Eigen::Vector2d& surveillance_ground_m,
                                           double max_distance_m);

/// Consecutive comparisons: flagged() once min_consecutive of them in a row disagreed. A
/// non-finite comparison neither counts nor resets the run.
class CrossChecker {
 public:
  explicit CrossChecker(const CrossCheckParams& params);  ///< throws argus::Error (usage)
  CrossCheckResult check(const Eigen::Vector3d& head_target_world_m,
                         const Eigen::Vector2d& surveillance_ground_m);
  [[nodiscard]] bool flagged() const { return run_ >= params_.min_consecutive; }
  [[nodiscard]] int consecutive_disagreements() const { return run_; }
  void reset() { run_ = 0; }

 private:
  CrossCheckParams params_;
  int run_ = 0;
};

}  // namespace argus::gaze
