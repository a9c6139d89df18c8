#pragma once
// Optical accommodation of seed 001 §3.
//
//  - Lens model, eqs. (19)-(20): bivariate polynomials of the focus and zoom motor settings,
//      BP(foc_p, zoom_p) = Σ_{i=0..n} Σ_{j=0..n−i} a_ij foc_p^i zoom_p^j,  NC = (n+1)(n+2)/2,
//    one for the effective focal length f, one for the focused target depth D, fitted by
//    linear least squares to a calibration table (the seed fits them "no matter the
//    calibration procedure adopted"; the table lives in config).
//    Motor settings in argus: the head plant's lens axes (services/vehicle_dynamics/core/
//    head_plant.hpp): foc_p = focus [dpt], zoom_p = zoom [mm]; the polynomial does not care.
//  - Auto-focus, §3.3: the lens-target distances D_left, D_right of eq. (22) (vergence.hpp),
//    zoom fixed during pursuit, and the depth polynomial solved for foc_p.
//  - Aperture, §3.1: "a background process that always try to achieve the best aperture
//    position using an hill climbing grey level variance maximum search".
//  - Sharpness, §3.2: the calibration table of eq. (20) is measured by focusing on targets at
//    known depths "using the Fibonacci maximum search procedure of Tennenrad focus criterion"
//    (OCR of Tenengrad: Tenenbaum 1970, the criterion of Krotkov 1987): tenengrad() and
//    FibonacciSearch below, the procedure in offline/lens_calibration.hpp.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "services/binocular_tracker/core/status.hpp"
#include "services/binocular_tracker/core/vergence.hpp"

namespace argus::gaze {

class BivariatePolynomial {
 public:
  /// The zero polynomial of order 0.
  BivariatePolynomial() = default;
  /// Coefficients in the order of eq. (19): i = 0..n (power of foc_p) outer, j = 0..n−i
  /// (power of zoom_p) inner: a_00, a_01, ..., a_0n, a_10, ..., a_n0.
  /// Throws argus::Error (usage) for order outside [0, kMaxOrder], a coefficient count other
  /// than NC, or a non-finite coefficient.
  BivariatePolynomial(int order, std::vector<double> coefficients);

  static constexpr int kMaxOrder = 8;
  /// NC = (n+1)(n+2)/2 (seed 001 §3.2).
  [[nodiscard]] static int coefficient_count(int order) { return (order + 1) * (order + 2) / 2; }
  /// Index of a_ij in coefficients() (i + j <= order).
  [[nodiscard]] static int index(int order, int i, int j);

  /// Eq. (19). kNonFinite for a NaN/inf setting (value 0).
  [[nodiscard]] Scalar evaluate(double foc_p, double zoom_p) const;
  [[nodiscard]] int order() const { return order_; }
  [[nodiscard]] const std::vector<double>& coefficients() const { return coefficients_; }
  [[nodiscard]] double coefficient(int i, int j) const {
    return coefficients_[static_cast<std::size_t>(index(order_, i, j))];
  }

 private:
  int order_ = 0;
  std::vector<double> coefficients_{0.0};
};

/// One row of a calibration table: the lens parameter (f [mm] or focused depth D [m]) measured
/// at a focus and zoom setting.
struct LensSample {
  double focus_setting = 0.0;
  double zoom_setting = 0.0;
  double value = 0.0;
};

struct PolynomialFit {
  /// kOk; kEmptyInput; kTooFewPoints (fewer samples than NC); kNonFinite; kDegenerate (the
  /// settings do not determine the coefficients, e.g. every sample at one zoom setting).
  Status status = Status::kEmptyInput;
  BivariatePolynomial polynomial;  ///< zero unless kOk
  double rms_residual = 0.0;       ///< sqrt(mean (BP − value)²) [value unit]
};

/// Least squares fit of eq. (19) of `order` to the samples (column-scaled
/// Householder QR with column pivoting: the monomials of a zoom in mm span many decades).
/// Throws argus::Error (usage) for an order outside [0, kMaxOrder].
[[nodiscard]] PolynomialFit fit_bivariate_polynomial(int order, std::span<const LensSample> samples);

/// The calibration table of the head plant's ideal lens (focused distance = 1 / focus [dpt],
/// dynamics::focus_distance_m) over focus [min, max] dpt (21 settings) and zoom 12.5-75 mm
/// (every 12.5 mm), fitted by eq. (19) of `order`: the table a config without one stands for.
[[nodiscard]] PolynomialFit ideal_lens_depth_model(int order, double focus_min_dpt, double focus_max_dpt);

struct AutoFocusParams {
  /// The focus setting range searched [foc_p unit]. Default: the plant's focus axis, seed 001
  /// Table 1 [1 … ∞] m = [0 … 1] dpt. min < max.
  double focus_min = 0.0;
  double focus_max = 1.0;
  /// The range is sampled this many times to bracket a root, then bisected. >= 2.
  int bracket_samples = 64;
  /// Bisection stops at this width [foc_p unit]. > 0.
  double tolerance = 1e-7;
};

void validate(const AutoFocusParams& p);

/// The focus setting at which `depth_model` (D = BP(foc_p, zoom_p), eq. (20)) focuses at
/// `depth_m` with the zoom at `zoom_setting`. The root of BP(·, zoom) − D nearest focus_min
/// that the sampling brackets. kNonFinite; kDegenerate for depth_m <= 0; kOutOfRange when no
/// setting in the range reaches the depth: value = the sampled setting whose model depth is
/// nearest (the best the lens can do, usable as a command).
[[nodiscard]] Scalar focus_for_depth(const BivariatePolynomial& depth_model, double depth_m,
                                     double zoom_setting, const AutoFocusParams& params);

struct FocusTargets {
  Status status = Status::kDegenerate;  ///< the worse of the two eyes (kOutOfRange: clamped)
  double left = 0.0;                    ///< focus setting of the left lens
  double right = 0.0;                   ///< focus setting of the right lens
};

/// seed 001 §3.3: focus of both eyes on the lens-target distances D_left, D_right of eq.
/// (22). A depth that is not kOk gives its status.
[[nodiscard]] FocusTargets auto_focus(const BivariatePolynomial& depth_model,
                                      const VergenceDepth& depth, double zoom_setting,
                                      const AutoFocusParams& params);

/// Grey-level variance of `image` in `roi` (empty roi: the whole image), in 8-bit grey-level
/// units² (the grey conversion of common/vision/image.hpp). Errors as check_image
/// (image_check.hpp); kSizeMismatch for a roi not inside the image.
[[nodiscard]] Scalar grey_variance(const cv::Mat& image, const cv::Rect& roi = {});

/// The Tenengrad focus criterion: the mean over `roi` (empty: the whole image) of the squared
/// Sobel gradient magnitude Gx² + Gy² of the grey image (8-bit grey levels, 3x3 Sobel), each
/// pixel counted only where the magnitude exceeds `threshold` (noise is not sharpness; 0
/// counts every pixel; kOutOfRange below 0). Larger = sharper. Errors as grey_variance;
/// kSizeMismatch also for a roi smaller than 3x3. The roi is cut out first: pixels outside it
/// do not count.
[[nodiscard]] Scalar tenengrad(const cv::Mat& image, const cv::Rect& roi = {}, double threshold = 0.0);

/// Fibonacci search (Kiefer 1953) for the maximum of a unimodal function on [lo, hi], one
/// evaluation at a time so that each can be a lens move and a frame: ask next(), measure
/// there, report(). After E evaluations the maximum is bracketed in [lower(), upper()] of
/// width 2 (hi − lo) / F_{E+1} (F_0 = F_1 = 1, F_2 = 2, ...; E = 20: 1/8856 of the range).
/// (Kiefer's optimal search ends with one more point an ε beside the last one, for about
/// (hi − lo) / F_E; that point adds nothing when the function is flat near its top, as an
/// 8-bit image's sharpness is.) Not for a function with several maxima (it finds one of them). A flat top (equal values:
/// an image whose blur is below what 8 bits show) is left on the side `ties` says, so that
/// two searches, one each way, find its two ends.
class FibonacciSearch {
 public:
  enum class Ties { kKeepUpper, kKeepLower };
  /// Throws argus::Error (usage) for non-finite bounds, lo >= hi, or evaluations outside
  /// [3, kMaxEvaluations].
  FibonacciSearch(double lo, double hi, int evaluations, Ties ties = Ties::kKeepUpper);

  static constexpr int kMaxEvaluations = 60;

  /// The argument to evaluate next (the last one once done()).
  [[nodiscard]] double next() const { return pending_ == 1 ? x1_ : x2_; }
  /// The value at next(); a non-finite value counts as smaller than any other. Ignored once
  /// done().
  void report(double value);
  [[nodiscard]] bool done() const { return done_; }
  /// The argument of the largest value reported (the midpoint of [lo, hi] before any).
  [[nodiscard]] double best() const { return best_x_; }
  [[nodiscard]] double best_value() const { return best_value_; }
  [[nodiscard]] int evaluations() const { return evaluations_; }
  /// The current bracket of the maximum.
  [[nodiscard]] double lower() const { return a_; }
  [[nodiscard]] double upper() const { return b_; }

 private:
  [[nodiscard]] double point(int numerator_index) const;

  std::vector<double> fib_;  ///< F_0 = 1, F_1 = 1, F_2 = 2, ... (index = evaluations left)
  double a_, b_, x1_ = 0.0, x2_ = 0.0, f1_ = 0.0, f2_ = 0.0;
  int k_;              ///< the index of the current interval's Fibonacci number
  int pending_ = 1;    ///< which point awaits its value: 1 = x1, 2 = x2
  bool have_x2_ = false;
  bool done_ = false;
  int evaluations_ = 0;
  Ties ties_;
  double best_x_, best_value_;
};

struct ApertureClimberParams {
  /// Aperture range [f-number]: seed 001 Table 1, [1.2 … 16]. min < max.
  double min_f_number = 1.2;
  double max_f_number = 16.0;
  /// First step [f-number]. Chosen: 1/8 of the range. > 0.
  double initial_step = 1.85;
  /// Converged when the step falls below this [f-number]. Chosen: ~100 plant quanta
  /// (range/50000, Table 1). (0, initial_step].
  double min_step = 0.03;
  /// The step is multiplied by this on every reversal. (0, 1).
  double shrink = 0.5;
  /// Once converged, a variance that differs from the converged one by more than this fraction
  /// restarts the climb (the scene brightness changed). > 0.
  double restart_relative_change = 0.25;
};

void validate(const ApertureClimberParams& p);

/// Hill climbing on the grey-level variance (seed 001 §3.1). Feed it, every time the lens
/// has reached the last target, the aperture the image was taken at and that image's variance;
/// it returns the next target: a step in the current direction while the variance grows,
/// reversal and a smaller step when it falls, hold once the step is below min_step, and a fresh
/// climb when the variance moves away from the converged value.
class ApertureClimber {
 public:
  /// Throws argus::Error (usage) for invalid params.
  explicit ApertureClimber(const ApertureClimberParams& params);

  /// The next aperture target [f-number], always within the range. A non-finite or negative
  /// input is counted (rejected_count) and answered with the previous target (the given
  /// aperture clamped into the range before any valid sample).
  double step(double aperture_f_number, double variance);

  [[nodiscard]] bool converged() const { return converged_; }
  [[nodiscard]] double best_aperture() const { return best_aperture_; }
  [[nodiscard]] double best_variance() const { return best_variance_; }
  [[nodiscard]] double current_step() const { return step_; }
  [[nodiscard]] uint64_t restarts() const { return restarts_; }
  [[nodiscard]] uint64_t rejected_count() const { return rejected_; }

 private:
  double propose();

  ApertureClimberParams params_;
  bool started_ = false;
  bool converged_ = false;
  double best_aperture_ = 0.0;
  double best_variance_ = 0.0;
  double direction_ = -1.0;  ///< first towards a wider aperture (more light)
  double step_ = 0.0;
  double target_ = 0.0;
  uint64_t restarts_ = 0;
  uint64_t rejected_ = 0;
};

}  // namespace argus::gaze
