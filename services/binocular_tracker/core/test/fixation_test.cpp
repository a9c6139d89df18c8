// Fine fixation by grey-level cross-correlation (seed 001 §2.2): the target's template found
// in an eye's image, as an offset from the image centre.
#include <gtest/gtest.h>

#include <cmath>

#include "common/core/error.hpp"
#include "services/binocular_tracker/core/fixation.hpp"

namespace argus::gaze {
namespace {

/// Sines of incommensurate wavelengths plus a broad bump: no repeat within the search region.
float texture(double x, double y) {
  const double bump = std::exp(-((x - 64) * (x - 64) + (y - 64) * (y - 64)) / (2.0 * 12.0 * 12.0));
  return static_cast<float>(100.0 + 25.0 * std::sin(0.21 * x + 0.07 * y) +
                            20.0 * std::sin(-0.09 * x + 0.25 * y + 1.0) +
                            15.0 * std::sin(0.37 * x + 0.29 * y + 2.0) +
                            12.0 * std::sin(0.55 * x - 0.13 * y + 0.4) + 80.0 * bump);
}

/// 128x128 image showing the texture moved by (dx, dy).
cv::Mat image(double dx, double dy) {
  cv::Mat m(128, 128, CV_32F);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) m.at<float>(y, x) = texture(x - dx, y - dy);
  }
  return m;
}

TEST(Fixation, FindsTheTargetOffsetFromTheImageCentre) {
  const FixationParams p;
  const cv::Mat templ = fovea_template(image(0, 0), p);
  ASSERT_EQ(templ.cols, p.template_px);
  for (const Eigen::Vector2d& shift : {Eigen::Vector2d(0, 0), Eigen::Vector2d(7, -4),
                                       Eigen::Vector2d(-12.4, 3.3)}) {
    const FixationMeasurement m = measure_fixation(image(shift.x(), shift.y()), templ, {0, 0}, p);
    ASSERT_EQ(m.status, Status::kOk) << shift.transpose();
    EXPECT_LT((m.error_px - shift).norm(), 0.2) << m.error_px.transpose();
    EXPECT_GT(m.score, 0.95);
  }
  // Found near a prediction beyond the search radius of the centre.
  const FixationMeasurement far = measure_fixation(image(35, 0), templ, {33, 0}, p);
  ASSERT_EQ(far.status, Status::kOk);
  EXPECT_NEAR(far.error_px.x(), 35.0, 0.2);
}

TEST(Fixation, FlatOrMissingTargetAndBadImagesAreErrorValues) {
  const FixationParams p;
  const cv::Mat templ = fovea_template(image(0, 0), p);
  const cv::Mat flat(128, 128, CV_8U, cv::Scalar(77));
  EXPECT_EQ(measure_fixation(flat, templ, {0, 0}, p).status, Status::kDegenerate);
  EXPECT_EQ(measure_fixation(image(0, 0), fovea_template(flat, p), {0, 0}, p).status,
            Status::kDegenerate);
  EXPECT_EQ(measure_fixation(cv::Mat(), templ, {0, 0}, p).status, Status::kEmptyInput);
  EXPECT_EQ(measure_fixation(image(0, 0), cv::Mat(), {0, 0}, p).status, Status::kEmptyInput);
  EXPECT_EQ(measure_fixation(image(0, 0), templ, {std::nan(""), 0}, p).status, Status::kNonFinite);
  EXPECT_EQ(measure_fixation(image(0, 0), templ, {500, 500}, p).status, Status::kSizeMismatch);
  EXPECT_TRUE(fovea_template(cv::Mat(8, 8, CV_8U), p).empty());
}

TEST(FixationParams, RejectBadValues) {
  FixationParams p;
  p.min_score = 1.0;
  EXPECT_THROW(validate(p), Error);
}

}  // namespace
}  // namespace argus::gaze
