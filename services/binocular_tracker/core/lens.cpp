#include "services/binocular_tracker/core/lens.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Core>
#include <Eigen/QR>
#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"
#include "common/vision/image.hpp"
#include "services/binocular_tracker/core/image_check.hpp"
#include "services/vehicle_dynamics/core/head_plant.hpp"

namespace argus::gaze {

namespace {

void require(bool ok, const std::string& field, const char* rule) {
  if (!ok) throw usage_error(field + ": " + rule);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

void require_order(int order) {
  require(order >= 0 && order <= BivariatePolynomial::kMaxOrder, "BivariatePolynomial.order",
          "must be in [0, 8]");
}

/// The monomials foc^i zoom^j in the order of eq. (19).
Eigen::VectorXd monomials(int order, double foc, double zoom) {
  Eigen::VectorXd m(BivariatePolynomial::coefficient_count(order));
  Eigen::Index k = 0;
  double fi = 1.0;
  for (int i = 0; i <= order; ++i) {
    double zj = 1.0;
    for (int j = 0; j <= order - i; ++j) {
      m(k++) = fi * zj;
      zj *= zoom;
    }
    fi *= foc;
  }
  return m;
}

}  // namespace

BivariatePolynomial::BivariatePolynomial(int order, std::vector<double> coefficients)
    : order_(order), coefficients_(std::move(coefficients)) {
  require_order(order);
  require(static_cast<int>(coefficients_.size()) == coefficient_count(order),
          "BivariatePolynomial.coefficients", "must hold (n+1)(n+2)/2 values");
  require(std::all_of(coefficients_.begin(), coefficients_.end(),
                      [](double a) { return std::isfinite(a); }),
          "BivariatePolynomial.coefficients", "must be finite");
}

int BivariatePolynomial::index(int order, int i, int j) {
  // Rows i' < i hold (order − i' + 1) coefficients each.
  return i * (order + 1) - i * (i - 1) / 2 + j;
}

Scalar BivariatePolynomial::evaluate(double foc_p, double zoom_p) const {
  if (!std::isfinite(foc_p) || !std::isfinite(zoom_p)) return {Status::kNonFinite, 0.0};
  const Eigen::VectorXd m = monomials(order_, foc_p, zoom_p);
  const Eigen::Map<const Eigen::VectorXd> a(coefficients_.data(),
                                            static_cast<Eigen::Index>(coefficients_.size()));
  const double v = m.dot(a);  // seed 001 eq. (19)
  if (!std::isfinite(v)) return {Status::kNonFinite, 0.0};
  return {Status::kOk, v};
}

PolynomialFit fit_bivariate_polynomial(int order, std::span<const LensSample> samples) {
  require_order(order);
  PolynomialFit out;
  if (samples.empty()) return out;
  const int nc = BivariatePolynomial::coefficient_count(order);
  if (static_cast<int>(samples.size()) < nc) {
    out.status = Status::kTooFewPoints;
    return out;
  }
  const auto m = static_cast<Eigen::Index>(samples.size());
  Eigen::MatrixXd A(m, nc);
  Eigen::VectorXd b(m);
  for (Eigen::Index r = 0; r < m; ++r) {
    const LensSample& s = samples[static_cast<std::size_t>(r)];
    if (!std::isfinite(s.focus_setting) || !std::isfinite(s.zoom_setting) ||
        !std::isfinite(s.value)) {
      out.status = Status::kNonFinite;
      return out;
    }
    A.row(r) = monomials(order, s.focus_setting, s.zoom_setting).transpose();
    b(r) = s.value;
  }
  // Column scaling: zoom^n in mm and foc^n in dpt differ by many decades.
  Eigen::VectorXd scale = A.colwise().norm().transpose();
  if (!A.allFinite() || !(scale.minCoeff() > 0.0)) {
    out.status = A.allFinite() ? Status::kDegenerate : Status::kNonFinite;
    return out;
  }
  const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
  qr.setThreshold(1e-10);
  if (qr.rank() < nc) {
    out.status = Status::kDegenerate;
    return out;
  }
  const Eigen::VectorXd a = qr.solve(b).cwiseQuotient(scale);
  if (!a.allFinite()) {
    out.status = Status::kDegenerate;
    return out;
  }
  out.polynomial = BivariatePolynomial(order, std::vector<double>(a.data(), a.data() + a.size()));
  out.rms_residual = std::sqrt((A * a - b).squaredNorm() / static_cast<double>(m));
  out.status = Status::kOk;
  return out;
}

void validate(const AutoFocusParams& p) {
  require(std::isfinite(p.focus_min) && std::isfinite(p.focus_max) && p.focus_min < p.focus_max,
          "AutoFocusParams.focus_min/focus_max", "must be finite with min < max");
  require(p.bracket_samples >= 2, "AutoFocusParams.bracket_samples", "must be >= 2");
  require(positive(p.tolerance), "AutoFocusParams.tolerance", "must be > 0");
}

Scalar focus_for_depth(const BivariatePolynomial& depth_model, double depth_m,
                       double zoom_setting, const AutoFocusParams& params) {
  if (!std::isfinite(depth_m) || !std::isfinite(zoom_setting)) return {Status::kNonFinite, 0.0};
  if (!(depth_m > 0.0)) return {Status::kDegenerate, 0.0};
  const auto g = [&](double foc) {
    const Scalar d = depth_model.evaluate(foc, zoom_setting);  // eq. (20): D = BP(foc, zoom)
    return d.ok() ? d.value - depth_m : std::nan("");
  };
  const int n = params.bracket_samples;
  const double width = params.focus_max - params.focus_min;
  double best_foc = params.focus_min, best_abs = std::numeric_limits<double>::infinity();
  double f0 = params.focus_min, g0 = g(f0);
  for (int k = 1; k <= n; ++k) {
    if (std::isfinite(g0) && std::fabs(g0) < best_abs) {
      best_abs = std::fabs(g0);
      best_foc = f0;
    }
    if (g0 == 0.0) return {Status::kOk, f0};
    const double f1 = params.focus_min + width * k / n;
    const double g1 = g(f1);
    if (std::isfinite(g0) && std::isfinite(g1) && (g0 < 0.0) != (g1 < 0.0)) {
      double lo = f0, hi = f1, glo = g0;
      while (hi - lo > params.tolerance) {
        const double mid = 0.5 * (lo + hi);
        const double gm = g(mid);
        if (!std::isfinite(gm)) break;
        if ((gm < 0.0) == (glo < 0.0)) {
          lo = mid;
          glo = gm;
        } else {
          hi = mid;
        }
      }
      return {Status::kOk, 0.5 * (lo + hi)};
    }
    f0 = f1;
    g0 = g1;
  }
  if (std::isfinite(g0) && std::fabs(g0) < best_abs) best_foc = f0;
  return {Status::kOutOfRange, best_foc};
}

FocusTargets auto_focus(const BivariatePolynomial& depth_model, const VergenceDepth& depth,
                        double zoom_setting, const AutoFocusParams& params) {
  FocusTargets out;
  if (depth.status != Status::kOk) {
    out.status = depth.status;
    return out;
  }
  // seed 001 §3.3: each lens focused on its own lens-target distance, eq. (22).
  const Scalar l = focus_for_depth(depth_model, depth.left_range_m, zoom_setting, params);
  const Scalar r = focus_for_depth(depth_model, depth.right_range_m, zoom_setting, params);
  const auto usable = [](const Scalar& s) {
    return s.status == Status::kOk || s.status == Status::kOutOfRange;
  };
  if (!usable(l) || !usable(r)) {
    out.status = usable(l) ? r.status : l.status;
    return out;
  }
  out.status = (l.ok() && r.ok()) ? Status::kOk : Status::kOutOfRange;
  out.left = l.value;
  out.right = r.value;
  return out;
}

Scalar grey_variance(const cv::Mat& image, const cv::Rect& roi) {
  const Status s = check_image(image);
  if (s != Status::kOk) return {s, 0.0};
  const cv::Rect whole(0, 0, image.cols, image.rows);
  const cv::Rect r = roi.empty() ? whole : roi;
  if ((r & whole) != r) return {Status::kSizeMismatch, 0.0};
  const cv::Mat grey = vision::to_gray_f32(image(r), "aperture image");
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  return {Status::kOk, stddev[0] * stddev[0]};
}

void validate(const ApertureClimberParams& p) {
  const std::string s = "ApertureClimberParams.";
  require(std::isfinite(p.min_f_number) && std::isfinite(p.max_f_number) && p.min_f_number > 0.0 &&
              p.min_f_number < p.max_f_number,
          s + "min_f_number/max_f_number", "must be finite with 0 < min < max");
  require(positive(p.initial_step), s + "initial_step", "must be > 0");
  require(positive(p.min_step) && p.min_step <= p.initial_step, s + "min_step",
          "must be in (0, initial_step]");
  require(std::isfinite(p.shrink) && p.shrink > 0.0 && p.shrink < 1.0, s + "shrink",
          "must be in (0, 1)");
  require(positive(p.restart_relative_change), s + "restart_relative_change", "must be > 0");
}

ApertureClimber::ApertureClimber(const ApertureClimberParams& params) : params_(params) {
  validate(params);
  target_ = params.max_f_number;
}

double ApertureClimber::propose() {
  const auto clamp = [&](double a) {
    return std::clamp(a, params_.min_f_number, params_.max_f_number);
  };
  double next = clamp(best_aperture_ + direction_ * step_);
  if (next == best_aperture_) {  // at a range end: the only way is back
    direction_ = -direction_;
    next = clamp(best_aperture_ + direction_ * step_);
  }
  target_ = next;
  return target_;
}

double ApertureClimber::step(double aperture_f_number, double variance) {
  if (!std::isfinite(aperture_f_number) || !std::isfinite(variance) || variance < 0.0) {
    ++rejected_;
    if (!started_ && std::isfinite(aperture_f_number)) {
      target_ = std::clamp(aperture_f_number, params_.min_f_number, params_.max_f_number);
    }
    return target_;
  }
  const double a = std::clamp(aperture_f_number, params_.min_f_number, params_.max_f_number);
  const auto restart = [&] {
    started_ = true;
    converged_ = false;
    best_aperture_ = a;
    best_variance_ = variance;
    step_ = params_.initial_step;
    return propose();
  };
  if (!started_) return restart();
  if (converged_) {
    const double change = std::fabs(variance - best_variance_);
    if (change > params_.restart_relative_change * std::max(best_variance_, 1e-9)) {
      ++restarts_;
      return restart();
    }
    return target_;
  }
  if (variance > best_variance_) {  // uphill: keep going this way
    best_aperture_ = a;
    best_variance_ = variance;
  } else {  // downhill or flat: turn round with a smaller step
    direction_ = -direction_;
    step_ *= params_.shrink;
  }
  if (step_ < params_.min_step) {
    converged_ = true;
    target_ = best_aperture_;
    return target_;
  }
  return propose();
}

PolynomialFit ideal_lens_depth_model(int order, double focus_min_dpt, double focus_max_dpt) {
  std::vector<LensSample> table;
  for (int i = 0; i <= 20; ++i) {
    const double foc = focus_min_dpt + (focus_max_dpt - focus_min_dpt) * i / 20.0;
    for (double zoom = 12.5; zoom <= 75.0; zoom += 12.5) {
      table.push_back({foc, zoom, dynamics::focus_distance_m(foc)});
    }
  }
  return fit_bivariate_polynomial(order, table);
}

Scalar tenengrad(const cv::Mat& image, const cv::Rect& roi, double threshold) {
  const Status s = check_image(image);
  if (s != Status::kOk) return {s, 0.0};
  const cv::Rect whole(0, 0, image.cols, image.rows);
  const cv::Rect r = roi.empty() ? whole : roi;
  if ((r & whole) != r || r.width < 3 || r.height < 3) return {Status::kSizeMismatch, 0.0};
  if (!std::isfinite(threshold)) return {Status::kNonFinite, 0.0};
  if (threshold < 0.0) return {Status::kOutOfRange, 0.0};
  const cv::Mat grey = vision::to_gray_f32(image(r), "focus image");
  cv::Mat gx, gy;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  const auto t2 = static_cast<float>(threshold * threshold);
  double sum = 0.0;
  for (int j = 0; j < gx.rows; ++j) {
    const float* x = gx.ptr<float>(j);
    const float* y = gy.ptr<float>(j);
    for (int i = 0; i < gx.cols; ++i) {
      const float m2 = x[i] * x[i] + y[i] * y[i];
      if (m2 > t2) sum += m2;
    }
  }
  return {Status::kOk, sum / static_cast<double>(r.area())};
}

FibonacciSearch::FibonacciSearch(double lo, double hi, int evaluations, Ties ties)
    : a_(lo), b_(hi), k_(evaluations + 1), ties_(ties), best_x_(0.5 * (lo + hi)),
      best_value_(-std::numeric_limits<double>::infinity()) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
    throw usage_error("FibonacciSearch: the bounds must be finite with lo < hi");
  }
  if (evaluations < 3 || evaluations > kMaxEvaluations) {
    throw usage_error("FibonacciSearch: evaluations must be in [3, " + std::to_string(kMaxEvaluations) + "]");
  }
  fib_.assign(static_cast<std::size_t>(k_) + 1, 1.0);
  for (std::size_t i = 2; i < fib_.size(); ++i) fib_[i] = fib_[i - 1] + fib_[i - 2];
  x1_ = point(k_ - 2);
  x2_ = point(k_ - 1);
}

double FibonacciSearch::point(int numerator_index) const {
  return a_ + fib_[static_cast<std::size_t>(numerator_index)] / fib_[static_cast<std::size_t>(k_)] * (b_ - a_);
}

void FibonacciSearch::report(double value) {
  if (done_) return;
  ++evaluations_;
  const double v = std::isfinite(value) ? value : -std::numeric_limits<double>::infinity();
  if (evaluations_ == 1 || v > best_value_ || (v == best_value_ && (ties_ == Ties::kKeepUpper) == (next() > best_x_))) {
    best_value_ = v;
    best_x_ = next();
  }
  if (!have_x2_ && pending_ == 1) {  // the first of the two opening points
    f1_ = v;
    pending_ = 2;
    return;
  }
  have_x2_ = true;
  (pending_ == 1 ? f1_ : f2_) = v;
  // The maximum of a unimodal function is on the side of the larger value. At k = 3 the next
  // point would coincide with the one kept (both at the middle): the search ends.
  const bool left = f1_ > f2_ || (f1_ == f2_ && ties_ == Ties::kKeepLower);
  if (k_ <= 3) {
    if (left) {
      b_ = x2_;
    } else {
      a_ = x1_;
    }
    done_ = true;
    return;
  }
  if (left) {
    b_ = x2_;
    x2_ = x1_;
    f2_ = f1_;
    --k_;
    x1_ = point(k_ - 2);
    pending_ = 1;
  } else {
    a_ = x1_;
    x1_ = x2_;
    f1_ = f2_;
    --k_;
    x2_ = point(k_ - 1);
    pending_ = 2;
  }
}

}  // namespace argus::gaze
