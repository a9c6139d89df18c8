// Thin lens: the circle of confusion against a hand computation of eq. (1), the depth of field
// around the focused distance, and Defocus on frames with known depths (in focus untouched,
// out of focus blurred, more blur with a wider aperture, per pixel, deterministic, bad input).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

#include "common/world/thin_lens.hpp"

namespace argus::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ThinLens lens_at(double focus_dioptre, double f_number = 4.0) {
  ThinLens l;
  l.focal_length_mm = 25.0;
  l.f_number = f_number;
  l.focus_dioptre = focus_dioptre;
  l.pixel_pitch_mm = 0.0275;  // 8.8 mm over 320 px, the head's eyes in deploy/surveillance
  return l;
}

/// A fine checkerboard (2 px squares): every blur shows.
cv::Mat checkerboard(int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const uint8_t v = ((i / 2 + j / 2) % 2) != 0 ? 220 : 30;
      m.at<cv::Vec3b>(j, i) = cv::Vec3b(v, static_cast<uint8_t>(v / 2), v);
    }
  }
  return m;
}

double laplacian_energy(const cv::Mat& bgr, const cv::Rect& roi) {
  cv::Mat grey, lap;
  cv::cvtColor(bgr(roi), grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, lap, CV_32F);
  return cv::mean(lap.mul(lap))[0];
}

TEST(ThinLens, BlurCircleFollowsEquationOne) {
  // f = 25 mm, N = 4: A = 6.25 mm; focused at 5 m: v = 25 / (1 − 0.005) = 25.1256 mm.
  const ThinLens l = lens_at(0.2);
  EXPECT_NEAR(blur_circle_px(l, kInf), 6.25 * 25.1256 * 0.2e-3 / 0.0275, 1e-3);
  EXPECT_NEAR(blur_circle_px(l, 2.0), 6.25 * 25.1256 * 0.3e-3 / 0.0275, 1e-3);
  EXPECT_DOUBLE_EQ(blur_circle_px(l, 5.0), 0.0);
  // Focused at infinity: c = A f / z.
  EXPECT_NEAR(blur_circle_px(lens_at(0.0), 5.0), 6.25 * 25.0 / 5000.0 / 0.0275, 1e-9);
  // Halving N doubles the circle.
  EXPECT_NEAR(blur_circle_px(lens_at(0.2, 2.0), 2.0), 2.0 * blur_circle_px(l, 2.0), 1e-12);
}

TEST(ThinLens, DepthOfFieldEndsWhereTheCircleReachesTheAcceptedSize) {
  const ThinLens l = lens_at(0.25);
  const DepthOfField d = depth_of_field(l, 1.0);
  EXPECT_LT(d.near_m, 4.0);
  EXPECT_GT(d.far_m, 4.0);
  EXPECT_NEAR(blur_circle_px(l, d.near_m), 1.0, 1e-9);
  EXPECT_NEAR(blur_circle_px(l, d.far_m), 1.0, 1e-9);
  EXPECT_TRUE(in_depth_of_field(l, 1.0, 4.0));
  EXPECT_FALSE(in_depth_of_field(l, 1.0, 0.5 * d.near_m));
  // A wider aperture has a shallower field.
  const DepthOfField wide = depth_of_field(lens_at(0.25, 1.2), 1.0);
  EXPECT_GT(wide.near_m, d.near_m);
  EXPECT_LT(wide.far_m, d.far_m);
  // Focused at infinity the field reaches it.
  EXPECT_TRUE(std::isinf(depth_of_field(lens_at(0.0), 1.0).far_m));
}

TEST(ThinLens, InvalidLensesAreRefused) {
  ThinLens l = lens_at(0.2);
  l.f_number = std::nan("");
  EXPECT_EQ(check(l), Status::kNonFinite);
  EXPECT_EQ(blur_circle_px(l, 2.0), 0.0);
  l = lens_at(-0.1);
  EXPECT_EQ(check(l), Status::kInvalidArgument);
  EXPECT_EQ(check(lens_at(41.0)), Status::kInvalidArgument);  // focused inside the focal length
  EXPECT_EQ(check(lens_at(39.0)), Status::kOk);              // 25.6 mm away: a real image
  EXPECT_EQ(depth_of_field(lens_at(0.2), 0.0).far_m, 0.0);
}

TEST(ThinLens, ExposureGoesAsTheInverseSquareOfTheFNumber) {
  EXPECT_DOUBLE_EQ(exposure_gain(4.0, 2.0, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(exposure_gain(4.0, 8.0, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(exposure_gain(0.0, 8.0, 2.0), 1.0);  // no exposure model
  EXPECT_DOUBLE_EQ(exposure_gain(4.0, std::nan(""), 2.0), 1.0);
}

TEST(Defocus, AFrameInFocusIsUntouchedAndOneOutOfFocusIsBlurred) {
  const cv::Mat sharp = checkerboard(96, 64);
  const cv::Mat depth(sharp.size(), CV_32FC1, cv::Scalar(5.0));
  Defocus defocus;
  cv::Mat out;
  ASSERT_EQ(defocus.apply(sharp, depth, lens_at(0.2), out), Status::kOk);
  EXPECT_EQ(cv::norm(out, sharp, cv::NORM_INF), 0.0);
  EXPECT_EQ(defocus.last_max_blur_px(), 0.0);

  const cv::Rect inner(16, 16, 64, 32);
  const double e_sharp = laplacian_energy(sharp, inner);
  ASSERT_EQ(defocus.apply(sharp, depth, lens_at(1.0), out), Status::kOk);  // focused at 1 m
  const double e_f4 = laplacian_energy(out, inner);
  EXPECT_NEAR(defocus.last_max_blur_px(), blur_circle_px(lens_at(1.0), 5.0), 0.05);
  ASSERT_EQ(defocus.apply(sharp, depth, lens_at(1.0, 1.2), out), Status::kOk);
  const double e_f12 = laplacian_energy(out, inner);
  EXPECT_LT(e_f4, 0.5 * e_sharp);
  EXPECT_LT(e_f12, 0.5 * e_f4);  // the wider aperture blurs more
  // The mean colour is kept (a blur moves light, it does not remove it).
  EXPECT_NEAR(cv::mean(out(inner))[0], cv::mean(sharp(inner))[0], 3.0);
}

TEST(Defocus, EachPixelTakesTheBlurOfItsOwnDepth) {
  const cv::Mat sharp = checkerboard(128, 64);
  cv::Mat depth(sharp.size(), CV_32FC1, cv::Scalar(4.0));
  depth(cv::Rect(64, 0, 64, 64)).setTo(kInf);  // the right half: sky
  Defocus defocus;
  cv::Mat out;
  ASSERT_EQ(defocus.apply(sharp, depth, lens_at(0.25, 1.2), out), Status::kOk);  // focused at 4 m
  const cv::Rect left(8, 8, 40, 48), right(80, 8, 40, 48);
  EXPECT_EQ(cv::norm(out(left), sharp(left), cv::NORM_INF), 0.0);
  EXPECT_LT(laplacian_energy(out, right), 0.2 * laplacian_energy(sharp, right));
  // NaN and non-positive depths are taken as in focus.
  depth(cv::Rect(64, 0, 32, 64)).setTo(std::nan(""));
  depth(cv::Rect(96, 0, 32, 64)).setTo(-1.0);
  ASSERT_EQ(defocus.apply(sharp, depth, lens_at(0.25, 1.2), out), Status::kOk);
  EXPECT_EQ(cv::norm(out, sharp, cv::NORM_INF), 0.0);
}

TEST(Defocus, IsDeterministicAndClipsTheCircle) {
  const cv::Mat sharp = checkerboard(64, 48);
  const cv::Mat depth(sharp.size(), CV_32FC1, cv::Scalar(1.2));
  Defocus a, b;
  cv::Mat oa, ob;
  ASSERT_EQ(a.apply(sharp, depth, lens_at(0.0, 1.2), oa), Status::kOk);
  ASSERT_EQ(b.apply(sharp, depth, lens_at(0.0, 1.2), ob), Status::kOk);
  ASSERT_EQ(a.apply(sharp, depth, lens_at(0.0, 1.2), oa), Status::kOk);  // reused buffers
  EXPECT_EQ(cv::norm(oa, ob, cv::NORM_INF), 0.0);
  Defocus clipped(DefocusParams{.max_blur_px = 2.0});
  ASSERT_EQ(clipped.apply(sharp, depth, lens_at(0.0, 1.2), ob), Status::kOk);
  EXPECT_DOUBLE_EQ(clipped.last_max_blur_px(), 2.0);
  EXPECT_GT(laplacian_energy(ob, cv::Rect(8, 8, 48, 32)), laplacian_energy(oa, cv::Rect(8, 8, 48, 32)));
  EXPECT_THROW(Defocus(DefocusParams{.max_blur_px = 0.0}), std::exception);
  EXPECT_THROW(Defocus(DefocusParams{.max_blur_px = 33.0}), std::exception);  // beyond the widest level
}

TEST(Defocus, TheBlurHasTheCirclesSecondMomentAndDoesNotShiftTheImage) {
  // A vertical edge (dark to bright between columns 47 and 48) at one depth: the derivative of
  // the blurred edge's row profile is the blur's horizontal marginal, whose variance must be
  // σ² = (c / 4)² and whose centroid the edge's place. For σ from the finest level to the
  // half-resolution ones.
  cv::Mat sharp(64, 96, CV_8UC3, cv::Scalar::all(20));
  sharp(cv::Rect(48, 0, 48, 64)).setTo(cv::Scalar::all(230));
  Defocus defocus(DefocusParams{.max_blur_px = 32.0});
  const ThinLens lens = lens_at(0.0, 1.2);  // focused at infinity: c = A f / z
  const double c_at_1m = blur_circle_px(lens, 1.0);
  for (const double sigma : {0.3, 0.75, 1.5, 2.5, 5.0}) {
    const double depth = c_at_1m / (4.0 * sigma);
    const cv::Mat depth_m(sharp.size(), CV_32FC1, cv::Scalar(depth));
    cv::Mat out;
    ASSERT_EQ(defocus.apply(sharp, depth_m, lens, out), Status::kOk);
    cv::Mat grey, profile;
    cv::cvtColor(out, grey, cv::COLOR_BGR2GRAY);
    cv::reduce(grey, profile, 0, cv::REDUCE_AVG, CV_64F);
    double mass = 0.0, first = 0.0, second = 0.0;
    for (int i = 0; i + 1 < profile.cols; ++i) {
      const double d = profile.at<double>(0, i + 1) - profile.at<double>(0, i);
      const double x = i + 0.5;
      mass += d;
      first += d * x;
      second += d * x * x;
    }
    const double centroid = first / mass;
    const double measured = std::sqrt(std::max(0.0, second / mass - centroid * centroid));
    EXPECT_NEAR(centroid, 47.5, 0.05) << "sigma " << sigma;
    EXPECT_NEAR(measured, sigma, 0.1 * sigma + 0.05) << "sigma " << sigma;
    EXPECT_NEAR(mass, 210.0, 1.0) << "sigma " << sigma;  // the edge's height is kept
  }
}

TEST(Defocus, WorksInPlace) {
  const cv::Mat sharp = checkerboard(64, 48);
  const cv::Mat depth(sharp.size(), CV_32FC1, cv::Scalar(1.5));
  Defocus defocus;
  cv::Mat expected, in_place = sharp.clone();
  ASSERT_EQ(defocus.apply(sharp, depth, lens_at(0.0, 1.2), expected), Status::kOk);
  ASSERT_EQ(defocus.apply(in_place, depth, lens_at(0.0, 1.2), in_place), Status::kOk);
  EXPECT_EQ(cv::norm(in_place, expected, cv::NORM_INF), 0.0);
}

TEST(Defocus, BadInputLeavesTheOutputAlone) {
  const cv::Mat sharp = checkerboard(32, 32);
  cv::Mat out(4, 4, CV_8UC3, cv::Scalar(7, 7, 7));
  Defocus defocus;
  EXPECT_EQ(defocus.apply(sharp, cv::Mat(16, 16, CV_32FC1, cv::Scalar(1.0)), lens_at(0.2), out),
            Status::kBadImageSize);
  EXPECT_EQ(defocus.apply(cv::Mat(), cv::Mat(), lens_at(0.2), out), Status::kBadImageSize);
  EXPECT_EQ(defocus.apply(sharp, cv::Mat(32, 32, CV_32FC1, cv::Scalar(1.0)), lens_at(std::nan("")), out),
            Status::kNonFinite);
  EXPECT_EQ(out.rows, 4);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(7, 7, 7));
  EXPECT_EQ(defocus.last_max_blur_px(), 0.0);
}

}  // namespace
}  // namespace argus::world
