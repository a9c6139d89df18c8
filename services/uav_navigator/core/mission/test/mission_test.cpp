#include "services/uav_navigator/core/mission/mission.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "common/core/error.hpp"

namespace argus::nav {
namespace {

VehicleView at(double x, double y, double z, double yaw = 0.0) {
  VehicleView v;
  v.position_m = {x, y, z};
  v.yaw_rad = yaw;
  return v;
}

Command strategy_says() {
  Command c;
  c.mode = CommandMode::kFly;
  c.forward_speed_mps = 1.0;
  c.yaw_ref_rad = 0.42;
  return c;
}

TEST(Mission, TakesOffWithoutVisionHoldingTheStartHeading) {
  Mission m({}, {100, 0});
  EXPECT_EQ(m.update(at(0, 0, 0, 0.3)), MissionPhase::kTakeOff);
  const Command c = m.command(at(0, 0, 0, 0.3), strategy_says());
  EXPECT_EQ(c.mode, CommandMode::kFly);
  EXPECT_TRUE(c.hold_altitude);
  EXPECT_DOUBLE_EQ(c.altitude_m, 10.0);
  EXPECT_DOUBLE_EQ(c.forward_speed_mps, 0.0);
  EXPECT_DOUBLE_EQ(c.yaw_ref_rad, 0.3);
}

TEST(Mission, NavigatesOnceAtCruiseAltitudeAndSettled) {
  Mission m({}, {100, 0});
  VehicleView v = at(0, 0, 9.9);
  v.velocity_world_mps.z() = 0.5;  // still climbing
  EXPECT_EQ(m.update(v), MissionPhase::kTakeOff);
  v.velocity_world_mps.z() = 0.05;
  EXPECT_EQ(m.update(v), MissionPhase::kNavigate);
  ASSERT_TRUE(m.last_transition());
  EXPECT_EQ(m.last_transition()->reason, TransitionReason::kReachedCruiseAltitude);
  const Command c = m.command(v, strategy_says());
  EXPECT_DOUBLE_EQ(c.yaw_ref_rad, 0.42);  // the strategy's command, used as it is
  EXPECT_FALSE(m.update(v) == MissionPhase::kTakeOff);
  EXPECT_FALSE(m.last_transition());  // no transition on this frame
}

TEST(Mission, ApproachesInsideTenMetresHeadingStraightForTheGoal) {
  Mission m({}, {10, 10});
  (void)m.update(at(0, 0, 10));
  ASSERT_EQ(m.phase(), MissionPhase::kNavigate);
  EXPECT_EQ(m.update(at(10, 0.5, 10)), MissionPhase::kApproach);  // 9.5 m away
  EXPECT_EQ(m.last_transition()->reason, TransitionReason::kWithinApproachRadius);
  // Facing east, goal to the north: turn on the spot first.
  Command c = m.command(at(10, 0.5, 10, 0.0), strategy_says());
  EXPECT_NEAR(c.yaw_ref_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(c.forward_speed_mps, 0.0);
  // Facing the goal: fly, at most 1 m/s.
  c = m.command(at(10, 0.5, 10, std::numbers::pi / 2), strategy_says());
  EXPECT_DOUBLE_EQ(c.forward_speed_mps, 1.0);
  // Slows down near the goal.
  c = m.command(at(10, 8, 10, std::numbers::pi / 2), strategy_says());
  EXPECT_NEAR(c.forward_speed_mps, 0.8, 1e-12);
}

TEST(Mission, LandsInsideOneMetreAndIsDoneWhenLanded) {
  Mission m({}, {0, 5});
  (void)m.update(at(0, 0, 10));
  (void)m.update(at(0, 0, 10));
  ASSERT_EQ(m.phase(), MissionPhase::kApproach);
  EXPECT_EQ(m.update(at(0, 4.1, 10, std::numbers::pi / 2)), MissionPhase::kLand);
  EXPECT_EQ(m.last_transition()->reason, TransitionReason::kWithinLandRadius);
  const Command c = m.command(at(0, 4.1, 9, std::numbers::pi / 2), strategy_says());
  EXPECT_EQ(c.mode, CommandMode::kLand);
  EXPECT_NEAR(c.forward_speed_mps, 0.3, 1e-9);  // 0.9 m short: closes at the clamp
  VehicleView down = at(0, 5, 0);
  down.landed = true;
  EXPECT_EQ(m.update(down), MissionPhase::kDone);
  EXPECT_EQ(m.last_transition()->reason, TransitionReason::kLanded);
  EXPECT_TRUE(m.finished());
}

TEST(Mission, FailsOnCollisionInAnyPhase) {
  Mission m({}, {100, 0});
  VehicleView v = at(0, 0, 3);
  v.collided = true;
  EXPECT_EQ(m.update(v), MissionPhase::kFailed);
  EXPECT_EQ(m.last_transition()->reason, TransitionReason::kCollided);
  EXPECT_EQ(m.command(v, strategy_says()).mode, CommandMode::kHold);
}

TEST(Mission, RadiiAreConfigurable) {
  MissionParams p;
  p.approach_radius_m = 20;
  p.land_radius_m = 2;
  Mission m(p, {0, 0});
  (void)m.update(at(15, 0, 10));
  EXPECT_EQ(m.update(at(15, 0, 10)), MissionPhase::kApproach);
  EXPECT_EQ(m.update(at(1.5, 0, 10)), MissionPhase::kLand);
}

TEST(Mission, RejectsBadParams) {
  MissionParams p;
  p.approach_radius_m = 0.5;  // inside the land radius
  EXPECT_THROW(Mission(p, {0, 0}), Error);
  EXPECT_THROW(Mission({}, {std::numeric_limits<double>::quiet_NaN(), 0}), Error);
}

TEST(AngleDiff, WrapsToMinusPiPi) {
  EXPECT_NEAR(angle_diff_rad(0.1, 2 * std::numbers::pi - 0.1), 0.2, 1e-12);
  EXPECT_NEAR(angle_diff_rad(-3.0, 3.0), 2 * std::numbers::pi - 6.0, 1e-12);
}

}  // namespace
}  // namespace argus::nav
