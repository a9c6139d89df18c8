#include "services/uav_navigator/core/flow_junction/flow_junction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/core/error.hpp"
#include "common/core/geometry.hpp"

namespace argus::nav {
namespace {

using geometry::deg_to_rad;

// ---- seed 002 Table 2 at its boundaries (160 px flow image) -------------------------------

TEST(PsiP1, Table2BandsAtTheirBoundaries) {
  // argus sign: positive = left (the seed's −7° for C_c < 55 is a turn to the left).
  EXPECT_NEAR(psi_p1_rad(0.0, 160), deg_to_rad(7), 1e-12);
  EXPECT_NEAR(psi_p1_rad(54.999, 160), deg_to_rad(7), 1e-12);
  EXPECT_NEAR(psi_p1_rad(55.0, 160), deg_to_rad(3), 1e-12);
  EXPECT_NEAR(psi_p1_rad(64.999, 160), deg_to_rad(3), 1e-12);
  EXPECT_NEAR(psi_p1_rad(65.0, 160), deg_to_rad(1.5), 1e-12);
  EXPECT_NEAR(psi_p1_rad(74.999, 160), deg_to_rad(1.5), 1e-12);
  EXPECT_EQ(psi_p1_rad(75.0, 160), 0.0);
  EXPECT_EQ(psi_p1_rad(80.0, 160), 0.0);
  EXPECT_EQ(psi_p1_rad(85.0, 160), 0.0);
  EXPECT_NEAR(psi_p1_rad(85.001, 160), -deg_to_rad(1.5), 1e-12);
  EXPECT_NEAR(psi_p1_rad(95.0, 160), -deg_to_rad(1.5), 1e-12);
  EXPECT_NEAR(psi_p1_rad(95.001, 160), -deg_to_rad(3), 1e-12);
  EXPECT_NEAR(psi_p1_rad(105.0, 160), -deg_to_rad(3), 1e-12);
  EXPECT_NEAR(psi_p1_rad(105.001, 160), -deg_to_rad(7), 1e-12);
  EXPECT_NEAR(psi_p1_rad(159.0, 160), -deg_to_rad(7), 1e-12);
}

TEST(PsiP1, ThresholdsScaleWithTheImageWidth) {
  // 320 px: the seed's 55 px becomes 110 px.
  EXPECT_NEAR(psi_p1_rad(109.99, 320), deg_to_rad(7), 1e-12);
  EXPECT_NEAR(psi_p1_rad(110.0, 320), deg_to_rad(3), 1e-12);
  EXPECT_EQ(psi_p1_rad(160.0, 320), 0.0);
  EXPECT_NEAR(psi_p1_rad(210.01, 320), -deg_to_rad(7), 1e-12);
}

TEST(PsiP2, Table3IsTable2WithTheOppositeSign) {
  // Expected centre on the left = obstacles on the left: turn right (negative in argus).
  EXPECT_NEAR(psi_p2_rad(54.999, 160), -deg_to_rad(7), 1e-12);
  EXPECT_NEAR(psi_p2_rad(55.0, 160), -deg_to_rad(3), 1e-12);
  EXPECT_NEAR(psi_p2_rad(65.0, 160), -deg_to_rad(1.5), 1e-12);
  EXPECT_EQ(psi_p2_rad(75.0, 160), 0.0);
  EXPECT_EQ(psi_p2_rad(85.0, 160), 0.0);
  EXPECT_NEAR(psi_p2_rad(85.001, 160), deg_to_rad(1.5), 1e-12);
  EXPECT_NEAR(psi_p2_rad(95.001, 160), deg_to_rad(3), 1e-12);
  EXPECT_NEAR(psi_p2_rad(105.001, 160), deg_to_rad(7), 1e-12);
}

TEST(ExpectedCentre, WeightsTheTemplateStartsByTheirSums) {
  vision::TemplateScan scan;
  scan.sums = {0, 0, 0, 1};  // all flow in the last template: start 3·2 = 6
  EXPECT_DOUBLE_EQ(expected_centre_px(scan, 5, 2), 6 + 2.0);
  scan.sums = {1, 1, 1, 1};  // flat: the middle start 3
  EXPECT_DOUBLE_EQ(expected_centre_px(scan, 5, 2), 3 + 2.0);
  scan.sums = {0, 0, 0, 0};  // no flow at all: the middle too
  EXPECT_DOUBLE_EQ(expected_centre_px(scan, 5, 2), 3 + 2.0);
}

// ---- seed 002 Table 4 ------------------------------------------------------------------------

TEST(JunctionTest, BothBelowThresholdAndBalancedIsAJunction) {
  const JunctionTest t = junction_test(0.2, 0.25, 0.5);
  EXPECT_TRUE(t.below_threshold);
  EXPECT_DOUBLE_EQ(t.ratio, 1.25);
  EXPECT_TRUE(t.junction);
}

TEST(JunctionTest, RatioOfOnePointFiveIsNotAJunction) {
  EXPECT_FALSE(junction_test(0.25, 0.375, 0.5).junction);   // ratio exactly 1.5
  EXPECT_TRUE(junction_test(0.25, 0.3749, 0.5).junction);   // just below
  EXPECT_FALSE(junction_test(0.375, 0.25, 0.5).junction);   // either way round
  EXPECT_DOUBLE_EQ(junction_test(0.375, 0.25, 0.5).ratio, 1.5);
}

TEST(JunctionTest, EitherSideAtOrAboveTLIsNotAJunction) {
  EXPECT_FALSE(junction_test(0.5, 0.45, 0.5).junction);
  EXPECT_FALSE(junction_test(0.45, 0.5, 0.5).junction);
  EXPECT_TRUE(junction_test(0.4999, 0.45, 0.5).junction);
}

TEST(JunctionTest, ZeroSides) {
  EXPECT_DOUBLE_EQ(junction_test(0, 0, 0.5).ratio, 1.0);
  EXPECT_TRUE(junction_test(0, 0, 0.5).junction);
  EXPECT_TRUE(std::isinf(junction_test(0, 0.1, 0.5).ratio));
  EXPECT_FALSE(junction_test(0, 0.1, 0.5).junction);
}

// Synthetic flow fields: the change of the flow is noisy (textured, near facades) where there
// are buildings and calm where the side is open.
cv::Mat noisy_flow(int rows, int cols, double left_sigma, double right_sigma, uint64_t seed) {
  cv::Mat f(rows, cols, CV_32FC2);
  cv::RNG rng(seed);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double s = c < cols / 2 ? left_sigma : right_sigma;
      f.at<cv::Vec2f>(r, c) = {static_cast<float>(rng.gaussian(s)), static_cast<float>(rng.gaussian(s))};
    }
  }
  return f;
}

JunctionTest classify(double left_sigma, double right_sigma, double tl) {
  const cv::Mat a = noisy_flow(120, 160, left_sigma, right_sigma, 1);
  const cv::Mat b = noisy_flow(120, 160, left_sigma, right_sigma, 2);
  const vision::JunctionStatistics s = vision::junction_statistics(a, b);
  return junction_test(s.magnitude_left, s.magnitude_right, tl, 1.5);
}

TEST(JunctionLogicOnFlowFields, StreetWithBuildingsOnBothSidesIsNoJunction) {
  const JunctionTest t = classify(1.0, 1.0, 0.5);
  EXPECT_FALSE(t.below_threshold);
  EXPECT_FALSE(t.junction);
}

TEST(JunctionLogicOnFlowFields, OpenOnBothSidesIsAJunction) {
  EXPECT_TRUE(classify(0.1, 0.1, 0.5).junction);
}

TEST(JunctionLogicOnFlowFields, OneSideOpenIsAWideStreetNotAJunction) {
  // Seed 002 §3.3: "if v_mR/v_mL is much larger than 1.5 ... there is not a junction".
  const JunctionTest t = classify(0.05, 0.15, 0.5);
  EXPECT_TRUE(t.below_threshold);
  EXPECT_GT(t.ratio, 1.5);
  EXPECT_FALSE(t.junction);
}

TEST(JunctionLogicOnFlowFields, SmallTLMissesTheJunctionThatALargerOneSees) {
  // Seed 002 Figs. 10/11: a lower threshold needs a much calmer flow to see a junction.
  // σ = 0.8 px/frame of flow change: v_m ≈ √2·σ² ≈ 0.9.
  EXPECT_TRUE(classify(0.8, 0.8, 1.5).junction);
  EXPECT_FALSE(classify(0.8, 0.8, 0.5).junction);
}

// ---- the action by the distance to the goal ----------------------------------------------------

TEST(ChooseAction, PicksTheActionNearestToTheGoal) {
  const Eigen::Vector2d p(0, 0);
  EXPECT_EQ(choose_action(p, 0.0, {100, 5}, 20, std::numbers::pi / 2).action, JunctionAction::kStraight);
  EXPECT_EQ(choose_action(p, 0.0, {10, 80}, 20, std::numbers::pi / 2).action, JunctionAction::kLeft);
  EXPECT_EQ(choose_action(p, 0.0, {10, -80}, 20, std::numbers::pi / 2).action, JunctionAction::kRight);
  // Heading north, a goal to the east is on the right.
  const ActionChoice c = choose_action(p, std::numbers::pi / 2, {50, 0}, 20, std::numbers::pi / 2);
  EXPECT_EQ(c.action, JunctionAction::kRight);
  EXPECT_NEAR(c.distance_m[2], 30.0, 1e-9);
  EXPECT_NEAR(c.distance_m[0], std::hypot(50.0, 20.0), 1e-9);
  EXPECT_NEAR(c.distance_m[1], 70.0, 1e-9);
}

// ---- the strategy, frame by frame -----------------------------------------------------------

cv::Mat texture(int rows, int cols, int shift_px) {
  cv::Mat img(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = c + shift_px;
      img.at<uint8_t>(r, c) = static_cast<uint8_t>(128 + 60 * std::sin(x * 0.09) * std::cos(r * 0.07));
    }
  }
  return img;
}

VehicleView view_at(double x, double y, double yaw, int frame) {
  VehicleView v;
  v.stamp_ns = frame * 40'000'000LL;
  v.position_m = {x, y, 10};
  v.yaw_rad = yaw;
  return v;
}

TEST(FlowJunction, ComputesFlowEveryGapFramesAndFliesAtOneMetrePerSecond) {
  FlowJunctionParams p;
  FlowJunction nav(p);
  int computed = 0;
  for (int k = 0; k < 21; ++k) {
    const auto out = nav.step(texture(480, 640, 4 * k), view_at(0.04 * k, 0, 0, k), {100, 0});
    computed += out.diagnostics.flow_computed ? 1 : 0;
    EXPECT_DOUBLE_EQ(out.command.forward_speed_mps, 1.0);
    EXPECT_DOUBLE_EQ(out.command.altitude_m, 10.0);
    EXPECT_EQ(out.diagnostics.flow_width_px == 0 || out.diagnostics.flow_width_px == 160, true);
  }
  EXPECT_EQ(computed, 4);  // frames 5, 10, 15, 20 (frame 0 starts the sequence)
  EXPECT_EQ(nav.diagnostics().flow_width_px, 160);
  EXPECT_EQ(nav.diagnostics().flow_height_px, 120);
}

TEST(FlowJunction, RejectsAFrameWhoseSizeChanges) {
  FlowJunction nav({});
  (void)nav.step(texture(480, 640, 0), view_at(0, 0, 0, 0), {100, 0});
  EXPECT_THROW((void)nav.step(texture(240, 320, 0), view_at(0, 0, 0, 1), {100, 0}), Error);
  EXPECT_THROW((void)nav.step(cv::Mat(), view_at(0, 0, 0, 1), {100, 0}), Error);
}

TEST(FlowJunction, AtAJunctionTurnsTowardsTheGoalWithTheFlowPaused) {
  // A featureless frame has zero flow: v_mL = v_mR = 0, ratio 1 — Table 4 sees a junction.
  FlowJunctionParams p;
  p.flow_frame_gap = 1;
  p.warmup_frames = 2;
  p.junction_confirm_frames = 2;
  p.turn_advance_m = 1.0;
  FlowJunction nav(p);
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(100));
  const Goal goal{0, 100};  // north, the vehicle flies east: turn left
  double x = 0;
  int frame = 0;
  bool declared = false;
  for (; frame < 20 && !declared; ++frame, x += 0.04) {
    const auto out = nav.step(flat, view_at(x, 0, 0, frame), goal);
    if (out.diagnostics.junction) {
      declared = true;
      EXPECT_EQ(out.diagnostics.decision.action, JunctionAction::kLeft);
      EXPECT_LT(out.diagnostics.decision.distance_m[1], out.diagnostics.decision.distance_m[0]);
    }
  }
  ASSERT_TRUE(declared);
  EXPECT_EQ(nav.state(), FlowJunctionState::kAdvance);
  // Fly on the advance distance, then the turn: zero speed, flow paused, yaw ref +90°.
  const auto out = nav.step(flat, view_at(x + 1.0, 0, 0, frame++), goal);
  EXPECT_EQ(out.diagnostics.state, FlowJunctionState::kTurn);
  EXPECT_TRUE(out.diagnostics.flow_paused);
  EXPECT_DOUBLE_EQ(out.command.forward_speed_mps, 0.0);
  EXPECT_NEAR(out.command.yaw_ref_rad, std::numbers::pi / 2, 1e-12);
  const auto mid = nav.step(flat, view_at(x + 1.0, 0, 0.8, frame++), goal);
  EXPECT_TRUE(mid.diagnostics.flow_paused);
  EXPECT_FALSE(mid.diagnostics.flow_computed);
  // On the new heading and still: cruise again on the new leg.
  (void)nav.step(flat, view_at(x + 1.0, 0, std::numbers::pi / 2, frame++), goal);
  const auto done = nav.step(flat, view_at(x + 1.0, 0, std::numbers::pi / 2, frame++), goal);
  EXPECT_EQ(done.diagnostics.state, FlowJunctionState::kCruise);
  EXPECT_DOUBLE_EQ(done.command.forward_speed_mps, 1.0);
  EXPECT_NEAR(done.command.yaw_ref_rad, std::numbers::pi / 2, 1e-12);
  // Table 4 is disarmed right after the turn: no second decision at the same junction.
  for (int k = 0; k < 10; ++k) {
    EXPECT_FALSE(nav.step(flat, view_at(x + 1.0, 0.04 * k, std::numbers::pi / 2, frame++), goal).diagnostics.junction);
  }
}

TEST(FlowJunction, RejectsBadParams) {
  FlowJunctionParams p;
  p.junction_threshold = 0;
  EXPECT_THROW(FlowJunction{p}, Error);
  p = {};
  p.strip_top_frac = 0.9;
  p.strip_bottom_frac = 0.5;
  EXPECT_THROW(FlowJunction{p}, Error);
}

}  // namespace
}  // namespace argus::nav
