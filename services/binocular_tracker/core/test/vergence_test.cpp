// Vergence of seed 001 §2.3 (eq. (9)), time-to-contact (eq. (5)) and triangulation (eqs.
// (21)-(22)) against closed forms and against the head kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "common/core/error.hpp"
#include "services/binocular_tracker/core/test/test_util.hpp"
#include "services/binocular_tracker/core/vergence.hpp"

namespace argus::gaze {
namespace {

using test::head_geometry;
using test::kFocalPx;
using test::project;

constexpr double kBaseline = 0.2794;  // 11 in

/// Δv_x [px/s] of a world point moving at `velocity` with the eyes held at q (finite
/// difference over 1 ms, centred).
double flow_disparity(const kinematics::PanTiltHeadGeometry& g, const kinematics::HeadAngles& q,
                      const Eigen::Vector3d& p, const Eigen::Vector3d& velocity) {
  const double h = 1e-3;
  const Eigen::Vector3d a = p - 0.5 * h * velocity, b = p + 0.5 * h * velocity;
  const double vl = (project(g, q, Eye::kLeft, b).x() - project(g, q, Eye::kLeft, a).x()) / h;
  const double vr = (project(g, q, Eye::kRight, b).x() - project(g, q, Eye::kRight, a).x()) / h;
  return vl - vr;
}

TEST(VergenceRate, Eq9IsHalfTheDisparityOverTheFocalLength) {
  const Scalar r = vergence_rate_rad_s(10.0, 500.0);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.value, 0.01);
  EXPECT_EQ(vergence_rate_rad_s(10.0, 0.0).status, Status::kDegenerate);
  EXPECT_EQ(vergence_rate_rad_s(10.0, -3.0).status, Status::kDegenerate);
  EXPECT_EQ(vergence_rate_rad_s(std::nan(""), 500.0).status, Status::kNonFinite);
  EXPECT_EQ(vergence_rate_rad_s(10.0, std::numeric_limits<double>::infinity()).status,
            Status::kNonFinite);
}

TEST(VergenceRate, MatchesTheVergenceChangeOfTheHeadKinematics) {
  // A target on the cyclopean axis moving in depth, the head panned and tilted towards it:
  // the flow disparity the eyes see, through eq. (9), must be the rate at which look_at's
  // symmetric vergence changes.
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  for (double depth : {3.0, 5.0, 8.0}) {
    for (double speed : {-1.5, 0.8}) {  // approaching, receding [m/s]
      kinematics::HeadAngles q;
      const Eigen::Vector3d dir = Eigen::Vector3d(0.8, 0.5, -0.15).normalized();
      // Place the target `depth` from the cyclopean eye along `dir`, iterate look_at.
      Eigen::Vector3d p = g.T_world_base.translation() + depth * dir;
      ASSERT_TRUE(kinematics::look_at(g, p, q));
      const Eigen::Vector3d c = kinematics::cyclopean_position(g, q);
      const Eigen::Vector3d axis = (p - c).normalized();
      const Eigen::Vector3d velocity = -speed * axis;  // speed > 0: towards the head
      const double dvx = flow_disparity(g, q, p, velocity);
      const Scalar rate = vergence_rate_rad_s(dvx, kFocalPx);
      ASSERT_TRUE(rate.ok());
      // The true rate: look_at at p ± velocity·h/2.
      const double h = 1e-3;
      kinematics::HeadAngles qa = q, qb = q;
      ASSERT_TRUE(kinematics::look_at(g, p - 0.5 * h * velocity, qa));
      ASSERT_TRUE(kinematics::look_at(g, p + 0.5 * h * velocity, qb));
      const double truth = (qb.vergence_left_rad - qa.vergence_left_rad) / h;
      EXPECT_NEAR(rate.value, truth, 1e-4 * std::fabs(truth) + 1e-9)
          << "depth " << depth << " speed " << speed;
      EXPECT_EQ(rate.value > 0.0, speed > 0.0) << "an approaching target converges the eyes";
    }
  }
}

TEST(VergenceRate, CommandAddsThePositionTermOnTheResidualDisparity) {
  VergenceParams p;
  p.position_gain_per_s = 2.0;
  // Target right of centre in the left eye, left of centre in the right eye: nearer than the
  // fixation point, converge.
  const Scalar r = vergence_rate_command_rad_s(0.0, 3.0, -3.0, 500.0, p);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.value, 2.0 * std::atan(3.0 / 500.0), 1e-12);
  // A common offset (both eyes right) is a pan error, not a vergence one.
  EXPECT_NEAR(vergence_rate_command_rad_s(0.0, 3.0, 3.0, 500.0, p).value, 0.0, 1e-15);
}

TEST(Triangulation, SymmetricVergenceClosedForm) {
  for (double d : {1.0, 3.0, 8.0, 30.0}) {
    const double v = std::atan2(kBaseline / 2, d);
    const VergenceDepth r = triangulate_vergence(kBaseline, {v, v});
    ASSERT_EQ(r.status, Status::kOk);
    EXPECT_NEAR(r.depth_m, d, 1e-12 * d);
    const double range = std::hypot(d, kBaseline / 2);
    EXPECT_NEAR(r.left_range_m, range, 1e-12 * d);   // eq. (22)
    EXPECT_NEAR(r.right_range_m, range, 1e-12 * d);
    EXPECT_NEAR(r.point_m.y(), 0.0, 1e-12);
  }
}

TEST(Triangulation, AsymmetricVergenceRecoversAnOffAxisPoint) {
  // The point (4, 0.7) m in the plane of the vergence axes, eyes at y = ±b/2.
  const Eigen::Vector2d pt(4.0, 0.7);
  const double vl = std::atan2(kBaseline / 2 - pt.y(), pt.x());   // left eye turns right: < 0 here
  const double vr = std::atan2(pt.y() + kBaseline / 2, pt.x());   // right eye turns left
  const VergenceDepth r = triangulate_vergence(kBaseline, {vl, vr});
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_NEAR(r.depth_m, pt.x(), 1e-12);
  EXPECT_NEAR(r.point_m.y(), pt.y(), 1e-12);
  EXPECT_NEAR(r.left_range_m, std::hypot(pt.x(), pt.y() - kBaseline / 2), 1e-12);
  EXPECT_NEAR(r.right_range_m, std::hypot(pt.x(), pt.y() + kBaseline / 2), 1e-12);
}

TEST(Triangulation, ParallelOrDivergingRaysAndBadInputAreErrorValues) {
  EXPECT_EQ(triangulate_vergence(kBaseline, {0.0, 0.0}).status, Status::kDegenerate);
  EXPECT_EQ(triangulate_vergence(kBaseline, {0.01, -0.02}).status, Status::kDegenerate);
  EXPECT_EQ(triangulate_vergence(0.0, {0.01, 0.01}).status, Status::kDegenerate);
  EXPECT_EQ(triangulate_vergence(kBaseline, {std::numbers::pi / 2, 0.01}).status,
            Status::kDegenerate);
  const VergenceDepth nan = triangulate_vergence(kBaseline, {std::nan(""), 0.01});
  EXPECT_EQ(nan.status, Status::kNonFinite);
  EXPECT_EQ(nan.depth_m, 0.0);
}

TEST(Triangulation, DepthErrorUnderThreePercentAt3To8mWithTenthPixelDisparityNoise) {
  // Issue 9: depth error < 3% at 3-8 m for the default baseline. The vergence joints point at
  // the target up to the correlation's residual, which is measured with 0.1 px noise per
  // eye; target_vergence() folds it in, triangulate_vergence() gives the depth.
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.1);
  double worst = 0.0;
  for (double d = 3.0; d <= 8.0 + 1e-9; d += 0.5) {
    const double v_true = std::atan2(kBaseline / 2, d);
    for (int k = 0; k < 400; ++k) {
      // The joints are off by up to 5 px worth of angle; the correlation sees that offset.
      const double off_l = (k % 11 - 5) / kFocalPx, off_r = (k % 7 - 3) / kFocalPx;
      const VergenceAngles joints{v_true - off_l, v_true - off_r};
      const double el = kFocalPx * std::tan(off_l) + noise(rng);
      const double er = -kFocalPx * std::tan(off_r) + noise(rng);
      VergenceAngles target;
      ASSERT_EQ(target_vergence(joints, el, er, kFocalPx, &target), Status::kOk);
      const VergenceDepth r = triangulate_vergence(kBaseline, target);
      ASSERT_EQ(r.status, Status::kOk);
      worst = std::max(worst, std::fabs(r.depth_m - d) / d);
    }
  }
  EXPECT_LT(worst, 0.03);
  RecordProperty("worst_relative_depth_error", std::to_string(worst));
}

TEST(TimeToContact, ApproachingTargetGivesDepthOverSpeed) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  VergenceParams params;
  for (double depth : {3.0, 6.0}) {
    for (double speed : {1.5, -1.0}) {
      kinematics::HeadAngles q;
      const Eigen::Vector3d p = g.T_world_base.translation() + Eigen::Vector3d(depth, 0.0, 0.0);
      ASSERT_TRUE(kinematics::look_at(g, p, q));
      const Eigen::Vector3d c = kinematics::cyclopean_position(g, q);
      const double z = (p - c).norm();
      const double dvx = flow_disparity(g, q, p, Eigen::Vector3d(-speed, 0.0, 0.0));
      const Scalar ttc = time_to_contact_s(dvx, q.vergence_left_rad, kFocalPx, params);
      ASSERT_TRUE(ttc.ok());
      // Eq. (5) gives Z_c / t_z with Z_c measured from the baseline, here the cyclopean eye.
      EXPECT_NEAR(ttc.value, z / speed, 1e-3 * z / std::fabs(speed))
          << "depth " << depth << " speed " << speed;
      // Eq. (6): Δv_x = 4 t_z f cos²θ / B with cos θ = sin v.
      const double s = std::sin(q.vergence_left_rad);
      EXPECT_NEAR(dvx, 4.0 * speed * kFocalPx * s * s / kBaseline, 1e-3 * std::fabs(dvx));
    }
  }
}

TEST(TimeToContact, NoMotionInDepthOrBadInputIsAnErrorValue) {
  VergenceParams params;
  EXPECT_EQ(time_to_contact_s(0.0, 0.02, 500.0, params).status, Status::kDegenerate);
  EXPECT_EQ(time_to_contact_s(5.0, 0.02, 0.0, params).status, Status::kDegenerate);
  EXPECT_EQ(time_to_contact_s(5.0, 0.0, 500.0, params).status, Status::kDegenerate);
  EXPECT_EQ(time_to_contact_s(std::nan(""), 0.02, 500.0, params).status, Status::kNonFinite);
  EXPECT_EQ(time_to_contact_s(std::nan(""), 0.02, 500.0, params).value, 0.0);
}

TEST(VergenceParams, ValidateNamesTheField) {
  VergenceParams p;
  p.correlation_every_n_frames = 0;
  try {
    validate(p);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("correlation_every_n_frames"), std::string::npos);
    EXPECT_EQ(e.code(), ExitCode::kUsage);
  }
}

}  // namespace
}  // namespace argus::gaze
