// Lens of seed 001 §3: the bivariate polynomial model (19)-(20) fitted by least squares,
// auto-focus from the vergence depth (§3.3, eq. (22)), aperture by hill climbing on the
// grey-level variance (§3.1).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"
#include "services/binocular_tracker/core/lens.hpp"

namespace argus::gaze {
namespace {

/// A calibration grid over the plant's lens axes: focus [0, 1] dpt x zoom [12.5, 75] mm.
std::vector<LensSample> grid(const BivariatePolynomial& truth, double noise_sigma = 0.0) {
  std::mt19937 rng(19);
  std::normal_distribution<double> noise(0.0, noise_sigma > 0 ? noise_sigma : 1.0);
  std::vector<LensSample> out;
  for (int i = 0; i <= 8; ++i) {
    for (int j = 0; j <= 8; ++j) {
      const double foc = i / 8.0, zoom = 12.5 + 62.5 * j / 8.0;
      const double n = noise_sigma > 0 ? noise(rng) : 0.0;
      out.push_back({foc, zoom, truth.evaluate(foc, zoom).value + n});
    }
  }
  return out;
}

TEST(BivariatePolynomial, CoefficientOrderIsThatOfEq19) {
  EXPECT_EQ(BivariatePolynomial::coefficient_count(0), 1);
  EXPECT_EQ(BivariatePolynomial::coefficient_count(2), 6);   // NC = (n+1)(n+2)/2
  EXPECT_EQ(BivariatePolynomial::coefficient_count(3), 10);
  // n = 2: a00 a01 a02 a10 a11 a20.
  EXPECT_EQ(BivariatePolynomial::index(2, 0, 2), 2);
  EXPECT_EQ(BivariatePolynomial::index(2, 1, 0), 3);
  EXPECT_EQ(BivariatePolynomial::index(2, 1, 1), 4);
  EXPECT_EQ(BivariatePolynomial::index(2, 2, 0), 5);
  const BivariatePolynomial p(2, {1.0, 2.0, 3.0, 4.0, 5.0, 6.0});
  const double f = 0.3, z = 2.0;
  EXPECT_NEAR(p.evaluate(f, z).value, 1 + 2 * z + 3 * z * z + 4 * f + 5 * f * z + 6 * f * f, 1e-12);
  EXPECT_EQ(p.coefficient(1, 1), 5.0);
  EXPECT_EQ(p.evaluate(std::nan(""), 1.0).status, Status::kNonFinite);
  EXPECT_THROW(BivariatePolynomial(2, {1.0, 2.0}), Error);
  EXPECT_THROW(BivariatePolynomial(-1, {}), Error);
}

TEST(PolynomialFit, RecoversKnownCoefficients) {
  // A focal-length-like model (order 3), f [mm] = zoom + focus terms, exact samples.
  const BivariatePolynomial truth(3, {0.4, 1.02, -1.5e-4, 2e-7, 0.8, 0.01, -3e-5, -0.6, 0.002, 0.15});
  const PolynomialFit fit = fit_bivariate_polynomial(3, grid(truth));
  ASSERT_EQ(fit.status, Status::kOk);
  for (std::size_t k = 0; k < truth.coefficients().size(); ++k) {
    const double a = truth.coefficients()[k];
    EXPECT_NEAR(fit.polynomial.coefficients()[k], a, 1e-7 * (1.0 + std::fabs(a))) << "a #" << k;
  }
  EXPECT_LT(fit.rms_residual, 1e-9);
}

TEST(PolynomialFit, NoisyTableGivesAResidualOfTheNoise) {
  const BivariatePolynomial truth(2, {3.0, -0.01, 1e-4, -2.0, 0.005, 0.5});
  const PolynomialFit fit = fit_bivariate_polynomial(2, grid(truth, 0.01));
  ASSERT_EQ(fit.status, Status::kOk);
  EXPECT_NEAR(fit.rms_residual, 0.01, 0.003);
  EXPECT_NEAR(fit.polynomial.evaluate(0.5, 40.0).value, truth.evaluate(0.5, 40.0).value, 0.01);
}

TEST(PolynomialFit, DegenerateTablesAreErrorValues) {
  const BivariatePolynomial truth(2, {3.0, -0.01, 1e-4, -2.0, 0.005, 0.5});
  EXPECT_EQ(fit_bivariate_polynomial(2, {}).status, Status::kEmptyInput);
  const std::vector<LensSample> all = grid(truth);
  const std::vector<LensSample> few(all.begin(), all.begin() + 5);
  EXPECT_EQ(fit_bivariate_polynomial(2, few).status, Status::kTooFewPoints);
  std::vector<LensSample> one_zoom;
  for (int i = 0; i < 20; ++i) one_zoom.push_back({i / 19.0, 30.0, 1.0 + i});
  EXPECT_EQ(fit_bivariate_polynomial(2, one_zoom).status, Status::kDegenerate);
  std::vector<LensSample> nan = grid(truth);
  nan[7].value = std::nan("");
  const PolynomialFit f = fit_bivariate_polynomial(2, nan);
  EXPECT_EQ(f.status, Status::kNonFinite);
  EXPECT_EQ(f.polynomial.evaluate(1.0, 1.0).value, 0.0);
  EXPECT_THROW((void)fit_bivariate_polynomial(9, grid(truth)), Error);
}

/// Focused depth D [m] = 1 + 9 (1 − foc) + 0.02 zoom: monotonic in the focus setting.
BivariatePolynomial depth_model() { return BivariatePolynomial(1, {10.0, 0.02, -9.0}); }

TEST(FocusForDepth, SolvesTheDepthPolynomialForTheFocusSetting) {
  const AutoFocusParams p;
  const double zoom = 25.0;
  for (double d : {2.0, 5.0, 10.0}) {
    const Scalar foc = focus_for_depth(depth_model(), d, zoom, p);
    ASSERT_TRUE(foc.ok()) << d;
    EXPECT_NEAR(foc.value, (10.0 + 0.02 * zoom - d) / 9.0, 1e-6);
  }
  // 20 m is beyond what the lens reaches at this zoom (max 10.5 m at foc = 0).
  const Scalar far = focus_for_depth(depth_model(), 20.0, zoom, p);
  EXPECT_EQ(far.status, Status::kOutOfRange);
  EXPECT_NEAR(far.value, 0.0, 1e-12);
  EXPECT_EQ(focus_for_depth(depth_model(), -1.0, zoom, p).status, Status::kDegenerate);
  EXPECT_EQ(focus_for_depth(depth_model(), std::nan(""), zoom, p).status, Status::kNonFinite);
}

TEST(AutoFocus, FocusesEachEyeOnItsLensTargetDistance) {
  // Eq. (22): with asymmetric vergence the two lens-target distances differ.
  const VergenceDepth depth = triangulate_vergence(0.2794, {0.01, 0.06});
  ASSERT_EQ(depth.status, Status::kOk);
  const FocusTargets f = auto_focus(depth_model(), depth, 25.0, {});
  ASSERT_EQ(f.status, Status::kOk);
  EXPECT_NEAR(depth_model().evaluate(f.left, 25.0).value, depth.left_range_m, 1e-5);
  EXPECT_NEAR(depth_model().evaluate(f.right, 25.0).value, depth.right_range_m, 1e-5);
  EXPECT_NE(f.left, f.right);
  const VergenceDepth parallel = triangulate_vergence(0.2794, {0.0, 0.0});
  EXPECT_EQ(auto_focus(depth_model(), parallel, 25.0, {}).status, Status::kDegenerate);
}

TEST(GreyVariance, KnownImageAndBadInput) {
  cv::Mat m(10, 10, CV_8U, cv::Scalar(0));
  m(cv::Rect(0, 0, 5, 10)).setTo(100);
  const Scalar v = grey_variance(m);
  ASSERT_TRUE(v.ok());
  EXPECT_NEAR(v.value, 2500.0, 1e-6);
  EXPECT_NEAR(grey_variance(m, cv::Rect(0, 0, 5, 10)).value, 0.0, 1e-9);
  EXPECT_EQ(grey_variance(cv::Mat()).status, Status::kEmptyInput);
  EXPECT_EQ(grey_variance(m, cv::Rect(8, 8, 5, 5)).status, Status::kSizeMismatch);
  cv::Mat f(4, 4, CV_32F, cv::Scalar(1.0f));
  f.at<float>(1, 1) = std::nanf("");
  EXPECT_EQ(grey_variance(f).status, Status::kNonFinite);
}

/// A unimodal variance curve of the aperture with its peak at `peak` [f-number].
double variance_at(double a, double peak, double height = 2000.0) {
  return height / (1.0 + 0.5 * (a - peak) * (a - peak));
}

double climb(ApertureClimber& c, double start, double peak, int max_steps, int* steps) {
  double a = start;
  for (*steps = 0; *steps < max_steps && !c.converged(); ++*steps) {
    a = c.step(a, variance_at(a, peak));  // the lens reaches each target before the next image
  }
  return a;
}

TEST(Tenengrad, GrowsWithSharpnessAndIgnoresWeakGradients) {
  // A vertical step of 100 grey levels: the two columns either side of it have |G| = 400 (the
  // 3x3 Sobel weighs a column's difference by 1 + 2 + 1 = 4).
  cv::Mat step(20, 20, CV_8UC1, cv::Scalar(50));
  step(cv::Rect(10, 0, 10, 20)).setTo(150);
  const Scalar sharp = tenengrad(step);
  ASSERT_TRUE(sharp.ok());
  // Two columns (either side of the edge) of |G|² = 400², over 400 pixels.
  EXPECT_NEAR(sharp.value, 2.0 * 20.0 * 400.0 * 400.0 / 400.0, 1e-6);
  cv::Mat blurred;
  cv::GaussianBlur(step, blurred, cv::Size(7, 7), 1.5);
  EXPECT_LT(tenengrad(blurred).value, 0.5 * sharp.value);
  // Weak gradients (noise) are not counted above the threshold.
  cv::Mat noise(20, 20, CV_8UC1);
  cv::randu(noise, 100, 104);
  EXPECT_GT(tenengrad(noise).value, 0.0);
  EXPECT_EQ(tenengrad(noise, {}, 40.0).value, 0.0);
  EXPECT_NEAR(tenengrad(step, {}, 40.0).value, sharp.value, 1e-6);
  // A roi sees only its part; bad input.
  EXPECT_EQ(tenengrad(step, cv::Rect(0, 0, 10, 20)).value, 0.0);  // ends at the step: does not see it
  EXPECT_EQ(tenengrad(step, cv::Rect(15, 0, 10, 20)).status, Status::kSizeMismatch);
  EXPECT_EQ(tenengrad(step, cv::Rect(0, 0, 2, 2)).status, Status::kSizeMismatch);
  EXPECT_NE(tenengrad(cv::Mat()).status, Status::kOk);
  EXPECT_EQ(tenengrad(step, {}, std::nan("")).status, Status::kNonFinite);
  EXPECT_EQ(tenengrad(step, {}, -1.0).status, Status::kOutOfRange);
}

TEST(FibonacciSearch, BracketsTheMaximumWithTheFibonacciRatio) {
  for (const double peak : {0.0, 0.137, 0.5, 0.81, 1.0}) {
    FibonacciSearch s(0.0, 1.0, 20);
    while (!s.done()) s.report(-std::fabs(s.next() - peak));  // unimodal, a kink at the peak
    EXPECT_EQ(s.evaluations(), 20);
    // F_21 = 17711 (F_0 = F_1 = 1): the bracket 2 / 17711 wide, holding the peak.
    EXPECT_NEAR(s.upper() - s.lower(), 2.0 / 17711.0, 1e-9) << peak;
    EXPECT_LE(s.lower(), peak + 1e-12);
    EXPECT_GE(s.upper(), peak - 1e-12);
    EXPECT_NEAR(s.best(), peak, 2.0 / 17711.0) << peak;
    const double kept = s.best();
    s.report(1e9);  // ignored once done
    EXPECT_EQ(s.best(), kept);
  }
  // Three evaluations: 2/5 of the range.
  FibonacciSearch three(2.0, 7.0, 3);
  EXPECT_DOUBLE_EQ(three.next(), 4.0);  // 2 + 2/5 · 5
  while (!three.done()) three.report(-(three.next() - 6.0) * (three.next() - 6.0));
  EXPECT_EQ(three.evaluations(), 3);
  EXPECT_NEAR(three.upper() - three.lower(), 2.0, 1e-12);
  EXPECT_LE(three.lower(), 6.0);
  EXPECT_GE(three.upper(), 6.0);
  // A NaN counts as the smallest value; bad construction throws.
  FibonacciSearch nan_left(0.0, 1.0, 10);
  while (!nan_left.done()) nan_left.report(nan_left.next() < 0.5 ? std::nan("") : 1.0 - nan_left.next());
  EXPECT_GE(nan_left.best(), 0.5);
  EXPECT_THROW(FibonacciSearch(1.0, 1.0, 10), Error);
  EXPECT_THROW(FibonacciSearch(0.0, 1.0, 2), Error);
  EXPECT_THROW(FibonacciSearch(0.0, std::nan(""), 10), Error);
}

TEST(ApertureClimber, ConvergesOnTheVarianceMaximum) {
  const ApertureClimberParams p;
  for (double start : {16.0, 1.2, 9.0}) {
    ApertureClimber c(p);
    int steps = 0;
    const double a = climb(c, start, 5.3, 200, &steps);
    ASSERT_TRUE(c.converged()) << "from " << start;
    EXPECT_NEAR(a, 5.3, 2.0 * p.min_step) << "from " << start;
    EXPECT_NEAR(c.best_aperture(), a, 1e-12);
    EXPECT_LT(steps, 60);
    EXPECT_GE(a, p.min_f_number);
    EXPECT_LE(a, p.max_f_number);
  }
}

TEST(ApertureClimber, PeakAtTheRangeEndAndABrightnessChange) {
  const ApertureClimberParams p;
  ApertureClimber c(p);
  int steps = 0;
  // Dark scene: the variance grows all the way to the widest aperture.
  double a = climb(c, 8.0, 0.0, 200, &steps);
  ASSERT_TRUE(c.converged());
  EXPECT_NEAR(a, p.min_f_number, 1e-12);
  // The light comes on: the variance at the held aperture drops, the climb restarts and
  // finds the new peak.
  a = c.step(a, variance_at(a, 11.0));
  EXPECT_FALSE(c.converged());
  EXPECT_EQ(c.restarts(), 1u);
  a = climb(c, a, 11.0, 200, &steps);
  ASSERT_TRUE(c.converged());
  EXPECT_NEAR(a, 11.0, 2.0 * p.min_step);
  // Steady scene: held.
  EXPECT_EQ(c.step(a, variance_at(a, 11.0)), a);
}

TEST(ApertureClimber, NonFiniteInputIsCountedAndIgnored) {
  ApertureClimber c(ApertureClimberParams{});
  const double t = c.step(8.0, 100.0);
  EXPECT_EQ(c.step(std::nan(""), 100.0), t);
  EXPECT_EQ(c.step(8.0, -1.0), t);
  EXPECT_EQ(c.rejected_count(), 2u);
}

TEST(LensParams, RejectBadValues) {
  ApertureClimberParams a;
  a.shrink = 1.0;
  EXPECT_THROW(ApertureClimber{a}, Error);
  a = {};
  a.min_step = 2.0 * a.initial_step;
  EXPECT_THROW(ApertureClimber{a}, Error);
  AutoFocusParams f;
  f.focus_max = f.focus_min;
  EXPECT_THROW(validate(f), Error);
}

}  // namespace
}  // namespace argus::gaze
