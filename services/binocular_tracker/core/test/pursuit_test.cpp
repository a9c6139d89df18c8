// Smooth pursuit of seed 001 §2.3: head-induced image motion (eqs. (14)-(18)) against finite
// differences of the head kinematics, target image velocity with the head's motion removed
// (eq. (10)), the two constant-acceleration Kalman filters on a constant-velocity target, the
// neck command V_des = V + K_p Δ and the vergence rate of eq. (9).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"
#include "common/core/time.hpp"
#include "services/binocular_tracker/core/pursuit.hpp"
#include "services/binocular_tracker/core/test/test_util.hpp"

namespace argus::gaze {
namespace {

using test::head_geometry;
using test::kFocalPx;
using test::project;

constexpr int64_t kFrameNs = 40'000'000;  // 25 Hz

kinematics::HeadAngles advance(kinematics::HeadAngles q, const HeadRates& r, double dt) {
  q.pan_rad += r.pan_rad_s * dt;
  q.tilt_rad += r.tilt_rad_s * dt;
  q.vergence_left_rad += r.vergence_left_rad_s * dt;
  q.vergence_right_rad += r.vergence_right_rad_s * dt;
  return q;
}

TEST(HeadInducedImageVelocity, MatchesFiniteDifferencesOfTheKinematics) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  const kinematics::HeadAngles q{.pan_rad = 0.4, .tilt_rad = -0.2, .vergence_left_rad = 0.03,
                                 .vergence_right_rad = 0.05};
  const std::array<HeadRates, 5> cases{{{.pan_rad_s = 0.5},
                                        {.tilt_rad_s = -0.7},
                                        {.vergence_left_rad_s = 0.3},
                                        {.vergence_right_rad_s = -0.2},
                                        {0.3, 0.2, -0.1, 0.15}}};
  for (const HeadRates& r : cases) {
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      for (const Eigen::Vector2d& px : {Eigen::Vector2d(0, 0), Eigen::Vector2d(40, -25)}) {
        const double z = 4.0;
        // The world point seen at px, depth z.
        const kinematics::EyePoses poses = kinematics::eye_poses(g, q);
        const Eigen::Isometry3d& T =
            eye == Eye::kLeft ? poses.T_world_left_camera : poses.T_world_right_camera;
        const Eigen::Vector3d p = T * Eigen::Vector3d(px.x() * z / kFocalPx, px.y() * z / kFocalPx, z);
        const double h = 1e-5;
        const Eigen::Vector2d fd =
            (project(g, advance(q, r, h / 2), eye, p) - project(g, advance(q, r, -h / 2), eye, p)) / h;
        const ImageVelocity v = head_induced_image_velocity(g, q, r, eye, px, z, kFocalPx);
        ASSERT_EQ(v.status, Status::kOk);
        EXPECT_LT((v.px_s - fd).norm(), 1e-4 * (1.0 + fd.norm()))
            << "eye " << static_cast<int>(eye) << " px " << px.transpose() << " got "
            << v.px_s.transpose() << " want " << fd.transpose();
      }
    }
  }
}

TEST(HeadInducedImageVelocity, DegenerateInputIsAnErrorValue) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  EXPECT_EQ(head_induced_image_velocity(g, {}, {.pan_rad_s = 1}, Eye::kLeft, {0, 0}, 4.0, 0.0).status,
            Status::kDegenerate);
  EXPECT_EQ(head_induced_image_velocity(g, {}, {.pan_rad_s = 1}, Eye::kLeft, {0, 0}, -1.0, 500).status,
            Status::kDegenerate);
  const ImageVelocity nan =
      head_induced_image_velocity(g, {}, {.pan_rad_s = std::nan("")}, Eye::kLeft, {0, 0}, 4.0, 500);
  EXPECT_EQ(nan.status, Status::kNonFinite);
  EXPECT_TRUE(nan.px_s.isZero());
}

// A smooth texture (sum of sines, wavelengths 10-40 px).
float texture(double x, double y) {
  return static_cast<float>(128.0 + 30.0 * std::sin(0.16 * x + 0.05 * y + 0.3) +
                            25.0 * std::sin(-0.07 * x + 0.19 * y + 1.1) +
                            12.0 * std::sin(0.31 * x + 0.21 * y + 2.0) +
                            10.0 * std::sin(0.11 * x - 0.43 * y + 0.7));
}

/// Frame k: a textured background moving by p per frame, with a disc (radius r, its own
/// texture) moving by q per frame centred in the image at k = 0.
cv::Mat frame(int k, cv::Point2d p, cv::Point2d q, double radius = 1e9) {
  cv::Mat m(96, 96, CV_32F);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      const double tx = x - k * q.x - 47.5, ty = y - k * q.y - 47.5;
      const bool in_target = tx * tx + ty * ty < radius * radius;
      m.at<float>(y, x) = in_target ? texture(1.7 * tx + 300, 1.3 * ty + 200)
                                    : 0.5f * texture(x - k * p.x, y - k * p.y);
    }
  }
  return m;
}

TEST(TargetImageVelocity, TotalAndOwnMotionOfATargetOnAMovingBackground) {
  const double dt = 0.04;
  const cv::Point2d p(1.5, -1.0), q(-2.0, 1.0);  // px per frame
  const cv::Mat f0 = frame(0, p, q, 30.0), f1 = frame(1, p, q, 30.0), f2 = frame(2, p, q, 30.0);
  TargetMotionParams params;
  const TargetImageMotion m =
      target_image_velocity(f0, f1, f2, Eigen::Vector2d(p.x, p.y) / dt, dt, params);
  ASSERT_EQ(m.status, Status::kOk);
  EXPECT_NEAR(m.total_px_s.x(), q.x / dt, 0.15 / dt);
  EXPECT_NEAR(m.total_px_s.y(), q.y / dt, 0.15 / dt);
  EXPECT_NEAR(m.own_px_s.x(), (q.x - p.x) / dt, 0.15 / dt);
  EXPECT_NEAR(m.own_px_s.y(), (q.y - p.y) / dt, 0.15 / dt);
}

TEST(TargetImageVelocity, BadImagesAreErrorValues) {
  TargetMotionParams params;
  const cv::Mat f = frame(0, {0, 0}, {0, 0});
  const Eigen::Vector2d p0 = Eigen::Vector2d::Zero();
  EXPECT_EQ(target_image_velocity(cv::Mat(), f, f, p0, 0.04, params).status, Status::kEmptyInput);
  EXPECT_EQ(target_image_velocity(f, f(cv::Rect(0, 0, 80, 80)).clone(), f, p0, 0.04, params).status,
            Status::kSizeMismatch);
  cv::Mat bad = f.clone();
  bad.at<float>(3, 3) = std::nanf("");
  EXPECT_EQ(target_image_velocity(f, bad, f, p0, 0.04, params).status, Status::kNonFinite);
  EXPECT_EQ(target_image_velocity(f, f, f, p0, 0.0, params).status, Status::kDegenerate);
  // The head turns 70 px in one frame: 10 px of the 64 px fovea are left after eq. (10),
  // less than the 16 px coarsest level.
  EXPECT_EQ(target_image_velocity(f, f, f, Eigen::Vector2d(1750.0, 0.0), 0.04, params).status,
            Status::kOutOfRange);
  EXPECT_EQ(target_image_velocity(f, f, f, Eigen::Vector2d(0.0, -1e12), 0.04, params).status,
            Status::kOutOfRange);
  const cv::Mat flat(96, 96, CV_8U, cv::Scalar(90));
  const TargetImageMotion m = target_image_velocity(flat, flat, flat, p0, 0.04, params);
  EXPECT_EQ(m.status, Status::kDegenerate);
  EXPECT_TRUE(m.own_px_s.isZero());
}

TEST(CommandStamps, EveryPeriodBetweenTwoFrames) {
  const int64_t ms = 1'000'000;
  EXPECT_EQ(command_stamps(0, 40 * ms, 10 * ms), (std::vector<int64_t>{0, 10 * ms, 20 * ms, 30 * ms}));
  EXPECT_EQ(command_stamps(5 * ms, 40 * ms, 10 * ms), (std::vector<int64_t>{10 * ms, 20 * ms, 30 * ms}));
  EXPECT_TRUE(command_stamps(40 * ms, 40 * ms, 10 * ms).empty());
  EXPECT_TRUE(command_stamps(0, 40 * ms, 0).empty());
}

TEST(PursuitController, KalmanFiltersFollowAConstantVelocityTarget) {
  // Both eyes see the target move at q' = (40, -12) px/s, measured with 5 px/s noise.
  const Eigen::Vector2d truth(40.0, -12.0);
  PursuitController c(PursuitParams{});
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 5.0);
  int64_t stamp = 0;
  for (int k = 0; k < 75; ++k, stamp += kFrameNs) {  // 3 s
    EyeMeasurement l, r;
    l.velocity_valid = r.velocity_valid = true;
    l.own_velocity_px_s = truth + Eigen::Vector2d(noise(rng), noise(rng));
    r.own_velocity_px_s = truth + Eigen::Vector2d(noise(rng), noise(rng));
    c.update(stamp, l, r);
  }
  // Predicted to each 10 ms command between the last frame and the next.
  const int64_t last = stamp - kFrameNs;
  for (int64_t t : command_stamps(last, last + kFrameNs, 10'000'000)) {
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      const auto v = c.predicted_velocity(eye, t);
      ASSERT_TRUE(v.has_value());
      EXPECT_LT((*v - truth).norm(), 3.0) << "at " << t;
    }
  }
  // The acceleration is estimated too (it is what the prediction extrapolates with); with
  // the default jerk density it is noisy but bounded: < 50 px/s² moves 10 ms by 0.5 px/s.
  EXPECT_NEAR(c.filter(Eye::kLeft, 0).acceleration(), 0.0, 50.0);
}

TEST(PursuitController, KalmanPredictionFollowsAConstantAcceleration) {
  // q'_x(t) = 10 + 30 t px/s: the prediction 30 ms after the last frame leads by 0.9 px/s.
  PursuitParams p;
  p.kalman.velocity_sigma = 0.5;
  PursuitController c(p);
  int64_t stamp = 0;
  for (int k = 0; k < 100; ++k, stamp += kFrameNs) {
    EyeMeasurement m;
    m.velocity_valid = true;
    m.own_velocity_px_s = {10.0 + 30.0 * time::ns_to_s(stamp), 0.0};
    c.update(stamp, m, m);
  }
  const int64_t last = stamp - kFrameNs;
  const auto v = c.predicted_velocity(Eye::kLeft, last + 30'000'000);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(v->x(), 10.0 + 30.0 * (time::ns_to_s(last) + 0.03), 0.3);
}

TEST(PursuitController, NeckVelocityHoldsTheTargetImageStill) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  const kinematics::HeadAngles q{.pan_rad = 0.2, .tilt_rad = -0.15, .vergence_left_rad = 0.025,
                                 .vergence_right_rad = 0.025};
  PursuitParams params;
  PursuitController c(params);
  const Eigen::Vector2d truth(30.0, 8.0);
  for (int k = 0; k < 50; ++k) {
    EyeMeasurement m;
    m.velocity_valid = true;
    m.own_velocity_px_s = truth;
    m.position_valid = true;  // on target: no position term
    c.update(k * kFrameNs, m, m);
  }
  const PursuitCommand cmd = c.command(49 * kFrameNs + 10'000'000, g, q, kFocalPx);
  ASSERT_EQ(cmd.status, Status::kOk);
  // The target moves right and down in the image: turn right (pan < 0) and look down.
  EXPECT_LT(cmd.rates.pan_rad_s, 0.0);
  EXPECT_LT(cmd.rates.tilt_rad_s, 0.0);
  // The head's motion at these rates moves the fixated point's image by −q' in both eyes.
  const double range = (0.2794 / 2) / std::sin(0.025);
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    const HeadRates neck{.pan_rad_s = cmd.rates.pan_rad_s, .tilt_rad_s = cmd.rates.tilt_rad_s};
    const ImageVelocity v = head_induced_image_velocity(g, q, neck, eye, {0, 0}, range, kFocalPx);
    ASSERT_EQ(v.status, Status::kOk);
    EXPECT_LT((v.px_s + truth).norm(), 0.5) << "eye " << static_cast<int>(eye);
  }
  // Same velocity in both eyes: no vergence motion.
  EXPECT_NEAR(cmd.rates.vergence_left_rad_s, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(cmd.rates.vergence_left_rad_s, cmd.rates.vergence_right_rad_s);
}

TEST(PursuitController, PositionTermTurnsTowardsTheTarget) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  PursuitParams params;
  params.pan_position_gain_per_s = 3.0;
  PursuitController c(params);
  EyeMeasurement m;
  m.velocity_valid = true;  // still target
  m.position_valid = true;
  m.fixation_error_px = {10.0, 0.0};  // 10 px right of centre in both eyes
  c.update(0, m, m);
  const kinematics::HeadAngles q{.vergence_left_rad = 0.02, .vergence_right_rad = 0.02};
  const PursuitCommand cmd = c.command(0, g, q, kFocalPx);
  ASSERT_EQ(cmd.status, Status::kOk);
  EXPECT_NEAR(cmd.rates.pan_rad_s, -3.0 * 10.0 / kFocalPx, 0.03 * 3.0 * 10.0 / kFocalPx);
  EXPECT_NEAR(cmd.rates.tilt_rad_s, 0.0, 1e-4);
}

TEST(PursuitController, VergenceRateFromTheFilteredFlowDisparity) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  PursuitController c(PursuitParams{});
  for (int k = 0; k < 30; ++k) {
    EyeMeasurement l, r;
    l.velocity_valid = r.velocity_valid = true;
    l.own_velocity_px_s = {6.0, 0.0};   // approaching: right in the left eye ...
    r.own_velocity_px_s = {-6.0, 0.0};  // ... left in the right eye
    c.update(k * kFrameNs, l, r);
  }
  const kinematics::HeadAngles q{.vergence_left_rad = 0.02, .vergence_right_rad = 0.02};
  const PursuitCommand cmd = c.command(29 * kFrameNs, g, q, kFocalPx);
  ASSERT_EQ(cmd.status, Status::kOk);
  EXPECT_NEAR(cmd.flow_disparity_x_px_s, 12.0, 0.5);
  EXPECT_NEAR(cmd.rates.vergence_left_rad_s, 12.0 / (2.0 * kFocalPx), 0.5 / (2.0 * kFocalPx));
  EXPECT_NEAR(cmd.rates.pan_rad_s, 0.0, 1e-3);
}

TEST(PursuitController, ErrorValuesWithoutMeasurementsOrFocalLength) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  PursuitController c(PursuitParams{});
  EXPECT_EQ(c.command(0, g, {}, kFocalPx).status, Status::kEmptyInput);
  EyeMeasurement m;
  m.velocity_valid = true;
  m.own_velocity_px_s = {1.0, 1.0};
  c.update(0, m, m);
  const PursuitCommand zero_f = c.command(0, g, {}, 0.0);
  EXPECT_EQ(zero_f.status, Status::kDegenerate);
  EXPECT_EQ(zero_f.rates.pan_rad_s, 0.0);
  EXPECT_EQ(c.command(0, g, {.pan_rad = std::nan("")}, kFocalPx).status, Status::kNonFinite);
  // A stale frame is counted and ignored.
  c.update(0, m, m);
  EXPECT_EQ(c.stale_count(), 2u);
  // NaN measurements do not reach the filters.
  m.own_velocity_px_s = {std::nan(""), 0.0};
  c.update(kFrameNs, m, m);
  EXPECT_TRUE(c.filter(Eye::kLeft, 0).state().allFinite());
  c.reset();
  EXPECT_FALSE(c.initialised());
}

TEST(PursuitParams, RejectsBadValues) {
  PursuitParams p;
  p.command_period_ns = 0;
  EXPECT_THROW(PursuitController{p}, Error);
  p = {};
  p.kalman.velocity_sigma = 0.0;
  EXPECT_THROW(PursuitController{p}, Error);
  p = {};
  p.vergence.min_flow_disparity_px_s = -1.0;
  EXPECT_THROW(PursuitController{p}, Error);
}

}  // namespace
}  // namespace argus::gaze
