// Saccade planning of seed 001 §2.2: neck and eyes at once, symmetric vergence, the cyclopean
// eye looking at the (led) target, within the head plant's joint limits.
#include <gtest/gtest.h>

#include <cmath>

#include "common/core/error.hpp"
#include "services/binocular_tracker/core/saccade.hpp"
#include "services/binocular_tracker/core/test/test_util.hpp"

namespace argus::gaze {
namespace {

using test::head_geometry;

TEST(MinMoveTime, TrapezoidTriangleAndInstantAcceleration) {
  dynamics::JointLimits lim{.min_rad = -1, .max_rad = 1, .max_speed_rad_s = 2.0, .max_accel_rad_s2 = 10.0};
  // Triangle below d = v²/a = 0.4 rad: t = 2 sqrt(d / a).
  EXPECT_NEAR(min_move_time_s(0.1, lim), 2.0 * std::sqrt(0.01), 1e-12);
  // Trapezoid: t = d / v + v / a.
  EXPECT_NEAR(min_move_time_s(-1.0, lim), 0.5 + 0.2, 1e-12);
  lim.max_accel_rad_s2 = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(min_move_time_s(1.0, lim), 0.5, 1e-12);
  EXPECT_EQ(min_move_time_s(0.0, lim), 0.0);
}

TEST(SaccadePlan, TheCyclopeanEyeLooksAtTheGroundTargetWithSymmetricVergence) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  const dynamics::HeadParams head = dynamics::triclops_head_params();
  SaccadeParams p;
  const dynamics::HeadState state;  // all joints at 0, at rest
  const Eigen::Vector2d ground(5.0, 2.0);
  const SaccadePlan plan = plan_saccade_to_ground(g, head, state, ground, Eigen::Vector2d::Zero(), p);
  ASSERT_EQ(plan.status, Status::kOk);
  EXPECT_DOUBLE_EQ(plan.angles.vergence_left_rad, plan.angles.vergence_right_rad);
  EXPECT_TRUE(plan.aim_world.isApprox(Eigen::Vector3d(5.0, 2.0, p.aim_height_m)));
  // Both optical axes pass through the aim point.
  Eigen::Vector3d fix;
  double gap = 1.0;
  ASSERT_TRUE(kinematics::fixation_point(kinematics::eye_poses(g, plan.angles), fix, &gap));
  EXPECT_LT((fix - plan.aim_world).norm(), 1e-6);
  EXPECT_LT(gap, 1e-6);
  // Position mode on all four joints, at the planned angles.
  for (const dynamics::JointCommand& c : plan.command.joints) {
    EXPECT_EQ(c.mode, dynamics::JointMode::kPosition);
  }
  EXPECT_DOUBLE_EQ(plan.command.joints[0].value, plan.angles.pan_rad);
  EXPECT_GT(plan.duration_s, 0.0);
}

TEST(SaccadePlan, LeadsAMovingTargetByThePredictedDuration) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  const dynamics::HeadParams head = dynamics::triclops_head_params();
  const dynamics::HeadState state;
  SaccadeParams p;
  p.lead_iterations = 5;
  const Eigen::Vector2d ground(4.0, -3.0), vel(0.0, 1.4);  // walking at 1.4 m/s
  const SaccadePlan plan = plan_saccade_to_ground(g, head, state, ground, vel, p);
  ASSERT_EQ(plan.status, Status::kOk);
  EXPECT_NEAR(plan.aim_world.x(), 4.0, 1e-12);
  EXPECT_NEAR(plan.aim_world.y(), -3.0 + 1.4 * plan.duration_s, 1e-3);
  EXPECT_GT(plan.aim_world.y(), -3.0);
  // Converged: the duration of the move to the aim point is the one the lead used.
  double d = 0.0;
  const std::array<double, 4> q{plan.angles.pan_rad, plan.angles.tilt_rad,
                                plan.angles.vergence_left_rad, plan.angles.vergence_right_rad};
  for (std::size_t j = 0; j < 4; ++j) d = std::max(d, min_move_time_s(q[j], head.joints[j]));
  EXPECT_NEAR(plan.duration_s, d, 1e-12);
}

TEST(SaccadePlan, OutsideTheJointLimitsIsClampedAndSaysSo) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  const dynamics::HeadParams head = dynamics::triclops_head_params();
  const dynamics::HeadState state;
  // Straight behind the head: pan ±180° is beyond TRICLOPS's ±96.3°.
  const SaccadePlan plan = plan_saccade_to_ground(g, head, state, {-6.0, 0.01}, {0.0, 0.0}, {});
  EXPECT_EQ(plan.status, Status::kOutOfRange);
  EXPECT_TRUE(plan.usable());
  EXPECT_LE(std::fabs(plan.angles.pan_rad), head.joints[0].max_rad + 1e-12);
}

TEST(SaccadePlan, DegenerateTargetsAreErrorValues) {
  const kinematics::PanTiltHeadGeometry g = head_geometry();
  const dynamics::HeadParams head = dynamics::triclops_head_params();
  const dynamics::HeadState state;
  const SaccadePlan nan =
      plan_saccade_to_point(g, head, state, {std::nan(""), 0, 0}, Eigen::Vector3d::Zero(), {});
  EXPECT_EQ(nan.status, Status::kNonFinite);
  EXPECT_FALSE(nan.usable());
  const Eigen::Vector3d at_eye = kinematics::cyclopean_position(g, {});
  EXPECT_EQ(plan_saccade_to_point(g, head, state, at_eye, Eigen::Vector3d::Zero(), {}).status,
            Status::kDegenerate);
}

TEST(SaccadeComplete, NeedsPositionAndRest) {
  SaccadeParams p;
  dynamics::HeadState s;
  kinematics::HeadAngles target{.pan_rad = 0.3, .tilt_rad = -0.1, .vergence_left_rad = 0.02,
                                .vergence_right_rad = 0.02};
  EXPECT_FALSE(saccade_complete(s, target, p));
  s.joints[0].position_rad = 0.3;
  s.joints[1].position_rad = -0.1;
  s.joints[2].position_rad = 0.0205;
  s.joints[3].position_rad = 0.02;
  EXPECT_TRUE(saccade_complete(s, target, p));
  s.joints[0].velocity_rad_s = 0.5;  // still moving
  EXPECT_FALSE(saccade_complete(s, target, p));
  s.joints[0].velocity_rad_s = std::nan("");
  EXPECT_FALSE(saccade_complete(s, target, p));
}

TEST(SaccadeParams, RejectsBadValues) {
  SaccadeParams p;
  p.settle_tolerance_rad = 0.0;
  EXPECT_THROW(validate(p), Error);
  p = {};
  p.lead_iterations = -1;
  EXPECT_THROW(validate(p), Error);
}

}  // namespace
}  // namespace argus::gaze
