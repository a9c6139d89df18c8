#pragma once
// Motion separation of seed 000 §4: split tracked points into static points (moving with
// the dominant, camera-induced motion), dynamic points (independently moving objects) and
// outliers (wrong flow vectors).
//
//  1. Fit the similarity T(R, t, s) to all correspondences (p_i, q_i = p_i + v_i),
//     seed 000 eq. (7) (see similarity.hpp).
//  2. Residual of each point, seed 000 eq. (8): d_i = ||(p_i + v_i) − (s·R·p_i + t)||².
//     The seed expects d_i ≈ 0 for static points, small for dynamic ones, very big for
//     outliers, and looks for two thresholds with
//        d_i <= k1: static,   k1 < d_i <= k2: dynamic,   d_i > k2: outlier.
//  3. k1: automatic two-class threshold on all residuals. If k1 does not exist there is
//     a single motion (the camera's) and every point is static.
//  4. k2: the same threshold applied again to the points above k1 (the mixed class of
//     dynamic points and outliers). Departure: with three classes Otsu's first cut can
//     fall in the dynamic/outlier gap instead (a few far outliers weigh more than many
//     near dynamic points). So the points below the first cut are tested too: if they
//     split, that split is k1 and the first cut is k2. If k2 does not exist, the whole mixed class is taken as
//     dynamic (the seed gives no rule for that case; without a second mode there is no
//     evidence of outliers).
//
// Choices where the seed is silent (all are fields of MotionSeparationParams):
//  - The two-class algorithm of (Yuan, 2004) is not printed; we use Otsu's criterion
//    (threshold.hpp) on x_i = ln(d_i + d_floor). Residuals span orders of magnitude
//    (noise ~0.1 px², object motion ~10 px², outliers ~1e3 px²); on raw d_i Otsu's
//    between-class variance is dominated by the outlier tail and the first cut falls
//    between dynamic points and outliers, which contradicts the meaning of k1 in the seed.
//    The log makes the criterion scale-free; d_floor (the flow noise level) keeps the
//    log of near-zero static residuals from spreading the static class towards −∞.
//  - "k does not exist": Otsu always returns a cut, so a cut counts as a threshold only if
//    its classes differ by a factor exp(μ1 − μ0) >= min_class_ratio in (d + d_floor)
//    (geometric means); a cut below min_threshold_px2 is raised to it (a residual that flow
//    noise can explain never makes a point non-static), and the threshold exists only if
//    some residual is still above it. Otsu's separability η is not used: at k1 the upper
//    class is itself two classes (dynamic + outliers), which lowers η of a correct cut to
//    the value of a cut through one mode (≈ 0.7 in the tests).
//  - Refit (robust bootstrap of eq. (7)): the seed minimises eq. (7) over "a set of n
//    static points", which are not known before the separation. A single least-squares fit
//    over all points is pulled by outliers and dynamic points (6% outliers of 25-80 px
//    spread the static residuals up to ~25 px² in the tests, and k1 is then not found).
//    Using the seed's own assumption that the camera motion is the dominant motion (more
//    than half of the points are static), T is refitted (a) on the half of the points with
//    the smallest residuals (concentration steps of least trimmed squares) until that half
//    stops changing, then (b) on all points with d_i <= trim_factor²·median(d) + d_floor
//    (the whole static class), until that set stops changing; at most refit_iterations
//    refits per phase. k1 and k2 are then computed on the residuals of the
//    final T. refit_iterations = 0 is the seed's single fit on all points.
//
// Units: image px; residuals and thresholds in px².

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/estimation/similarity.hpp"
#include "common/estimation/status.hpp"

namespace argus::estimation {

enum class PointClass : uint8_t { kStatic = 0, kDynamic = 1, kOutlier = 2 };

struct MotionSeparationParams {
  /// d_floor [px²]: residual level of flow noise; (0.5 px)² by default (the LK
  /// forward-backward check of seed 000 §3 keeps e_i < 0.1 px; the similarity only
  /// approximates the projected camera motion, hence the margin). > 0.
  double residual_floor_px2 = 0.25;
  /// Minimum ratio of the class geometric means of (d + d_floor) for a threshold, >= 1.
  double min_class_ratio = 4.0;
  /// Smallest admissible threshold [px²], >= 0: (1 px)², ten times the LK accuracy.
  double min_threshold_px2 = 1.0;
  /// Maximum refits of T per bootstrap phase (0 = the seed's single fit), >= 0.
  int refit_iterations = 5;
  /// Dominant-motion set of a refit: d_i <= trim_factor²·median(d) + d_floor. 3 keeps all
  /// static points of Gaussian flow noise (P(d > 9·median) ≈ 2e-3) and drops motions of a
  /// few px. >= 1.
  double trim_factor = 3.0;
};

struct MotionSeparation {
  /// kOk; kEmptyInput; kTooFewPoints (n < 2); kSizeMismatch (p, v lengths); kNonFinite (a
  /// NaN/inf coordinate); kDegenerate (the similarity fit is, see similarity.hpp). Unless
  /// kOk, the vectors are empty and the thresholds +inf.
  Status status = Status::kEmptyInput;
  Similarity2d transform;             ///< T of the last fit
  std::vector<double> residuals_px2;  ///< d_i, seed 000 eq. (8), w.r.t. `transform`
  std::vector<PointClass> labels;     ///< one per input point
  bool k1_found = false;
  double k1_px2 = std::numeric_limits<double>::infinity();
  bool k2_found = false;
  double k2_px2 = std::numeric_limits<double>::infinity();
  std::size_t static_count = 0;
  std::size_t dynamic_count = 0;
  std::size_t outlier_count = 0;
  int refits_done = 0;
};

/// Validates params; throws argus::Error (usage) when a field is outside its range.
void validate(const MotionSeparationParams& params);

/// seed 000 §4 on points p_i [px] with flow vectors v_i [px] (q_i = p_i + v_i).
/// Throws only for invalid params (see validate()).
[[nodiscard]] MotionSeparation separate_motion(std::span<const Eigen::Vector2d> p,
                                               std::span<const Eigen::Vector2d> v,
                                               const MotionSeparationParams& params = {});

/// Steps 3-4 alone, on residuals [px²] of another motion constraint (e.g. the epipolar
/// residuals of a known camera motion, services/uav_navigator/core/egomotion_sensors): the
/// same thresholds k1, k2 and labels. `transform` stays the identity. kEmptyInput for no
/// residual, kNonFinite for a NaN, infinite or negative one (vectors then empty). Throws
/// only for invalid params.
[[nodiscard]] MotionSeparation separate_by_residuals(std::span<const double> residuals_px2,
                                                     const MotionSeparationParams& params = {});

}  // namespace argus::estimation
