// Fine fixation by grey-level cross-correlation (seed 001 §2.2): the target's template found
// in an eye's image, as an offset from the image centre.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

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

/// A 320x240 grey view after a gross saccade: the textured plaza moved by `background_dx` (the
/// head still settling) and plainly coloured upright walkers (centre column offset from the
/// image centre, width) painted over it: their inside does not change as they move.
cv::Mat settling_view(double background_dx, const std::vector<std::pair<double, double>>& walkers) {
  cv::Mat m(240, 320, CV_8U);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      const double u = x - background_dx;
      // Paving of a few px (the plaza's): strong contrast at the scale the acquisition sees.
      m.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(150.0 + 45.0 * std::sin(0.45 * u + 0.3 * y) +
                                                       40.0 * std::sin(-0.35 * u + 0.5 * y + 1.0));
    }
  }
  const double cx = (m.cols - 1) / 2.0;
  for (const auto& [offset, width] : walkers) {
    const int x0 = static_cast<int>(std::lround(cx + offset - width / 2.0));
    cv::rectangle(m, cv::Rect(x0, 30, static_cast<int>(width), 190), cv::Scalar(35), cv::FILLED);
  }
  return m;
}

TEST(Fixation, AcquisitionFindsTheWalkerBesideWhereTheSaccadeLooked) {
  const FixationParams p;
  // Measured in the plaza: the saccade landed 30-40 px beside a 50-60 px wide walker, the
  // view still moving 3 px per frame, the walker 6 px per frame over the ground.
  const cv::Mat a = settling_view(0.0, {{36.0, 56.0}});
  const cv::Mat b = settling_view(-3.2, {{39.0, 56.0}});
  const TargetAcquisition acq = acquire_moving_target(a, b, {-3.5, 0.0}, 2.0 * 56.0, p);
  ASSERT_EQ(acq.status, Status::kOk);
  EXPECT_NEAR(acq.background_shift_px.x(), -3.2, 0.15);  // the head predicted -3.5
  // Centred on the walker (columns 39 ± 28 of the second view); the template there holds it
  // and both its edges, with little background.
  EXPECT_NEAR(acq.offset_x_px, 39.0, 4.0);
  const int w = template_width(b, {acq.offset_x_px, 0.0}, p);
  EXPECT_GE(w, 56 + 2);
  EXPECT_LE(w, p.max_template_width_px);
  const cv::Mat t = fovea_template(b, p, {acq.offset_x_px, 0.0}, w);
  ASSERT_EQ(t.cols, w);
  ASSERT_EQ(t.rows, p.template_px);
  EXPECT_GT(cv::countNonZero(t <= 36), 0.6 * static_cast<double>(t.total())) << "mostly walker";
  EXPECT_EQ(cv::countNonZero(t(cv::Rect(0, 0, 1, t.rows)) <= 36), 0) << "the left edge inside";
  EXPECT_EQ(cv::countNonZero(t(cv::Rect(t.cols - 1, 0, 1, t.rows)) <= 36), 0) << "the right edge inside";
  // A walker wider than the widest template: the least move that puts it inside.
  FixationParams narrow = p;
  narrow.max_template_width_px = 40;
  const TargetAcquisition on = acquire_moving_target(settling_view(0.0, {{-5.0, 80.0}}),
                                                     settling_view(-3.2, {{0.0, 80.0}}), {-2.0, 0.0}, 160.0, narrow);
  ASSERT_EQ(on.status, Status::kOk);
  EXPECT_NEAR(on.offset_x_px, 0.0, 1e-9);
}

TEST(Fixation, TemplateWidensUntilItHasHorizontalStructure) {
  const FixationParams p;
  // Textured everywhere: the square.
  EXPECT_EQ(template_width(image(0, 0), {0, 0}, p), p.template_px);
  // Inside a horizontally striped walker 70 px wide: wide enough for its edges.
  cv::Mat m = settling_view(0.0, {});
  for (int y = 30; y < 220; ++y) {
    for (int x = 125; x < 195; ++x) m.at<uint8_t>(y, x) = static_cast<uint8_t>((y / 6) % 2 ? 60 : 30);
  }
  const int w = template_width(m, {0, 0}, p);
  EXPECT_GE(w, 70);
  EXPECT_LE(w, p.max_template_width_px);
  EXPECT_EQ(template_width(cv::Mat(), {0, 0}, p), p.template_px);
}

TEST(Fixation, AcquisitionTakesTheMoverNearestTheCentreAndNothingWhenNothingMoves) {
  const FixationParams p;
  const TargetAcquisition two = acquire_moving_target(settling_view(0.0, {{-80.0, 30.0}, {30.0, 40.0}}),
                                                      settling_view(-2.0, {{-76.0, 30.0}, {35.0, 40.0}}), {-2.0, 0.0}, 60.0, p);
  ASSERT_EQ(two.status, Status::kOk);
  EXPECT_GT(two.offset_x_px, 15.0);
  EXPECT_LT(two.offset_x_px, 55.0);
  // The tracker's own grey images are float (vision::to_gray_f32, grey levels 0-255): the same.
  cv::Mat fa, fb;
  settling_view(0.0, {{-80.0, 30.0}, {30.0, 40.0}}).convertTo(fa, CV_32F);
  settling_view(-2.0, {{-76.0, 30.0}, {35.0, 40.0}}).convertTo(fb, CV_32F);
  const TargetAcquisition as_float = acquire_moving_target(fa, fb, {-2.0, 0.0}, 60.0, p);
  ASSERT_EQ(as_float.status, Status::kOk);
  EXPECT_NEAR(as_float.offset_x_px, two.offset_x_px, 0.5);
  EXPECT_EQ(acquire_moving_target(fa, settling_view(0.0, {}), {0, 0}, 60.0, p).status, Status::kDegenerate)
      << "one float, one 8-bit";
  // The head's motion alone is compensated: nothing to acquire.
  EXPECT_EQ(acquire_moving_target(settling_view(0.0, {{36.0, 56.0}}), settling_view(-3.2, {{32.8, 56.0}}), {-3.0, 0.0}, 112.0, p).status,
            Status::kDegenerate);
  EXPECT_EQ(acquire_moving_target(cv::Mat(), settling_view(0.0, {}), {0, 0}, 100.0, p).status, Status::kEmptyInput);
  cv::Mat colour;
  cv::cvtColor(settling_view(0.0, {}), colour, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(acquire_moving_target(colour, colour, {0, 0}, 100.0, p).status, Status::kDegenerate);
  EXPECT_EQ(acquire_moving_target(settling_view(0.0, {}), cv::Mat(10, 10, CV_8U, cv::Scalar(1)), {0, 0}, 100.0, p).status,
            Status::kSizeMismatch);
  EXPECT_EQ(acquire_moving_target(settling_view(0.0, {}), settling_view(0.0, {}), {0, 0}, std::nan(""), p).status,
            Status::kNonFinite);
  // A template beside the centre, and none that would leave the image.
  EXPECT_EQ(fovea_template(settling_view(0.0, {}), p, {100.0, 0.0}).cols, p.template_px);
  EXPECT_TRUE(fovea_template(settling_view(0.0, {}), p, {150.0, 0.0}).empty());
}

TEST(FixationParams, RejectBadValues) {
  FixationParams p;
  p.min_score = 1.0;
  EXPECT_THROW(validate(p), Error);
  p = FixationParams{};
  p.acquire_window_px = 0;
  EXPECT_THROW(validate(p), Error);
  p = FixationParams{};
  p.acquire_change_grey = std::nan("");
  EXPECT_THROW(validate(p), Error);
  p = FixationParams{};
  p.max_template_width_px = p.template_px - 1;
  EXPECT_THROW(validate(p), Error);
}

}  // namespace
}  // namespace argus::gaze
