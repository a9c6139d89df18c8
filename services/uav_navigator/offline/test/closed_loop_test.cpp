// Closed-loop missions (renderer + dynamics + navigator in one process): the UAV reaches the
// goal and lands within 1 m without a collision, and the same mission runs bit-identically.
#include "services/uav_navigator/offline/closed_loop.hpp"

#include <gtest/gtest.h>

#include "services/uav_navigator/offline/goals.hpp"

namespace argus::nav {
namespace {

ClosedLoopParams mission_to(const NamedGoal& g) {
  ClosedLoopParams p;
  p.start_position_m = {g.start.x_m, g.start.y_m, 0.0};
  p.start_yaw_rad = g.start_yaw_rad;
  p.goal = g.goal;
  p.timeout_s = 240.0;
  return p;
}

void expect_reached(const NamedGoal& g) {
  const MissionSummary s = run_closed_loop(mission_to(g));
  SCOPED_TRACE(format_summary(s));
  EXPECT_EQ(s.result, MissionResult::kReached) << g.name;
  EXPECT_GE(s.landing_error_m, 0.0);
  EXPECT_LT(s.landing_error_m, 1.0);
  for (const auto& e : s.events) EXPECT_EQ(e.find("collision"), std::string::npos) << e;
}

const NamedGoal& goal_named(std::string_view name) {
  for (const auto& g : kCityGoals) {
    if (g.name == name) return g;
  }
  throw std::runtime_error("no goal " + std::string(name));
}

TEST(ClosedLoop, StraightAlongStreetZeroFromTheDefaultStart) { expect_reached(goal_named("east_street0")); }

TEST(ClosedLoop, TurnsFromTheWideStreetIntoTheNarrowOne) { expect_reached(goal_named("wide_to_narrow_left")); }

TEST(ClosedLoop, SameMissionTwiceIsBitIdentical) {
  ClosedLoopParams p = mission_to(goal_named("east_street0"));
  p.timeout_s = 20.0;  // take-off and some flow-guided flight
  p.path_every_frames = 1;
  const MissionSummary a = run_closed_loop(p);
  const MissionSummary b = run_closed_loop(p);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (size_t i = 0; i < a.path.size(); ++i) {
    ASSERT_EQ(a.path[i].position_m, b.path[i].position_m) << i;  // exact, not near
    ASSERT_EQ(a.path[i].yaw_rad, b.path[i].yaw_rad) << i;
  }
  EXPECT_EQ(format_summary(a), format_summary(b));
}

// The other goals of goals.hpp (longer flights): label `slow`.
class ClosedLoopSlow : public ::testing::TestWithParam<size_t> {};
TEST_P(ClosedLoopSlow, ReachesTheGoal) { expect_reached(kCityGoals[GetParam()]); }
INSTANTIATE_TEST_SUITE_P(Goals, ClosedLoopSlow, ::testing::Range<size_t>(2, kCityGoals.size()));

}  // namespace
}  // namespace argus::nav
