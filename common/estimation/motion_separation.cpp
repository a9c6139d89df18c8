#include "common/estimation/motion_separation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <sstream>

#include "common/core/error.hpp"
#include "common/estimation/threshold.hpp"

namespace argus::estimation {

namespace {

struct Threshold {
  bool found = false;
  double value_px2 = std::numeric_limits<double>::infinity();
};

// Two-class threshold on residuals d (px²) per the header: Otsu on ln(d + d_floor).
Threshold find_threshold(const std::vector<double>& d, const MotionSeparationParams& params) {
  std::vector<double> x(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) x[i] = std::log(d[i] + params.residual_floor_px2);
  const TwoClassSplit split = otsu_split(x);
  Threshold out;
  if (split.status != Status::kOk) return out;
  if (split.upper_mean - split.lower_mean < std::log(params.min_class_ratio)) return out;
  // A cut below the noise level is raised to it (a residual that flow noise can explain never
  // makes a point non-static); the split stands if some of the upper class is still above.
  const double k = std::max(std::exp(split.threshold) - params.residual_floor_px2, params.min_threshold_px2);
  if (std::none_of(d.begin(), d.end(), [k](double di) { return di > k; })) return out;
  out.found = true;
  out.value_px2 = k;
  return out;
}

// Steps 3-4 of the header on out.residuals_px2.
void classify_residuals(const MotionSeparationParams& params, MotionSeparation& out) {
  const std::vector<double>& d = out.residuals_px2;
  // First cut on all residuals. Otsu on three classes can cut either gap: if the part
  // below the cut still holds two classes, the cut was the dynamic/outlier gap (k2) and the
  // lower split is k1; otherwise the cut is k1 and k2 is sought above it (seed 000 §4).
  const Threshold first = find_threshold(d, params);
  Threshold k1 = first;
  Threshold k2;
  if (first.found) {
    std::vector<double> lower;
    std::vector<double> upper;
    for (const double di : d) (di <= first.value_px2 ? lower : upper).push_back(di);
    const Threshold below = find_threshold(lower, params);
    if (below.found) {
      k1 = below;
      k2 = first;
    } else {
      k2 = find_threshold(upper, params);  // applied again above k1
    }
  }
  out.k1_found = k1.found;
  out.k1_px2 = k1.value_px2;
  out.k2_found = k2.found;
  out.k2_px2 = k2.value_px2;
  out.labels.assign(d.size(), PointClass::kStatic);
  out.static_count = out.dynamic_count = out.outlier_count = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] <= out.k1_px2) {
      out.labels[i] = PointClass::kStatic;
      ++out.static_count;
    } else if (d[i] <= out.k2_px2) {
      out.labels[i] = PointClass::kDynamic;
      ++out.dynamic_count;
    } else {
      out.labels[i] = PointClass::kOutlier;
      ++out.outlier_count;
    }
  }
}

}  // namespace

void validate(const MotionSeparationParams& params) {
  std::ostringstream os;
  if (!(params.residual_floor_px2 > 0.0) || !std::isfinite(params.residual_floor_px2)) {
    os << "motion separation: residual_floor_px2=" << params.residual_floor_px2
       << " must be finite and > 0";
  } else if (!(params.min_threshold_px2 >= 0.0) || !std::isfinite(params.min_threshold_px2)) {
    os << "motion separation: min_threshold_px2=" << params.min_threshold_px2
       << " must be finite and >= 0";
  } else if (!(params.min_class_ratio >= 1.0) || !std::isfinite(params.min_class_ratio)) {
    os << "motion separation: min_class_ratio=" << params.min_class_ratio
       << " must be finite and >= 1";
  } else if (!(params.trim_factor >= 1.0) || !std::isfinite(params.trim_factor)) {
    os << "motion separation: trim_factor=" << params.trim_factor << " must be finite and >= 1";
  } else if (params.refit_iterations < 0) {
    os << "motion separation: refit_iterations=" << params.refit_iterations << " must be >= 0";
  }
  if (!os.str().empty()) throw usage_error(os.str());
}

MotionSeparation separate_motion(std::span<const Eigen::Vector2d> p,
                                 std::span<const Eigen::Vector2d> v,
                                 const MotionSeparationParams& params) {
  validate(params);
  MotionSeparation out;
  if (p.size() != v.size()) {
    out.status = (p.empty() && v.empty()) ? Status::kEmptyInput : Status::kSizeMismatch;
    return out;
  }
  std::vector<Eigen::Vector2d> q(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) q[i] = p[i] + v[i];
  const SimilarityFit fit = fit_similarity(p, q);  // seed 000 eq. (7), all points
  if (fit.status != Status::kOk) {
    out.status = fit.status;
    return out;
  }
  out.status = Status::kOk;
  out.transform = fit.transform;

  // Robust bootstrap of eq. (7) over the dominant (static) motion, see header.
  // Phase A (concentration steps of least trimmed squares): refit on the half of the points
  // with the smallest residuals. Phase B: refit on all points that agree with the dominant
  // motion, d_i <= trim_factor²·median(d) + d_floor.
  for (int phase = 0; phase < 2; ++phase) {
    std::vector<char> in_set(p.size(), 1);
    for (int it = 0; it < params.refit_iterations; ++it) {
      const std::vector<double> d = similarity_residuals(out.transform, p, v);
      std::vector<double> sorted = d;
      const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
      std::nth_element(sorted.begin(), mid, sorted.end());
      const double median = *mid;
      const double cut =
          phase == 0 ? median
                     : params.trim_factor * params.trim_factor * median + params.residual_floor_px2;
      std::vector<char> next(p.size(), 0);
      std::vector<Eigen::Vector2d> ps;
      std::vector<Eigen::Vector2d> qs;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (d[i] <= cut) {
          next[i] = 1;
          ps.push_back(p[i]);
          qs.push_back(q[i]);
        }
      }
      if (next == in_set) break;  // converged
      const SimilarityFit refit = fit_similarity(ps, qs);
      if (refit.status != Status::kOk) break;  // keep the previous, valid transform
      out.transform = refit.transform;
      in_set = std::move(next);
      ++out.refits_done;
    }
  }
  out.residuals_px2 = similarity_residuals(out.transform, p, v);  // seed 000 eq. (8)
  classify_residuals(params, out);
  return out;
}

MotionSeparation separate_by_residuals(std::span<const double> residuals_px2,
                                       const MotionSeparationParams& params) {
  validate(params);
  MotionSeparation out;
  if (residuals_px2.empty()) return out;  // kEmptyInput
  for (const double d : residuals_px2) {
    if (!std::isfinite(d) || d < 0.0) {
      out.status = Status::kNonFinite;
      return out;
    }
  }
  out.status = Status::kOk;
  out.residuals_px2.assign(residuals_px2.begin(), residuals_px2.end());
  classify_residuals(params, out);
  return out;
}

}  // namespace argus::estimation
