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

TEST(ClosedLoop, TurnsFromTheWideStreetIntoTheNarrowOne) {
  const MissionSummary s = run_closed_loop(mission_to(goal_named("wide_to_narrow_left")));
  SCOPED_TRACE(format_summary(s));
  EXPECT_EQ(s.result, MissionResult::kReached);
  EXPECT_LT(s.landing_error_m, 1.0);
  ASSERT_FALSE(s.decisions.empty());
  EXPECT_EQ(s.decisions.front().choice.action, JunctionAction::kLeft);
  EXPECT_LT(s.decisions.front().position_m.x(), 48.0);  // seen ahead, before the crossing
}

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

// The threshold experiment of seed 002 (Figs. 10 and 11: T_L 0.5 "cannot see narrow roads",
// 1.5 turns from the wide road into the narrow one). Ours: with T_L = 0.06 the UAV turns left
// into the 8 m street x = 48 (the test above); with a twelfth of it, it flies straight past
// that street. Measured difference to the seed: our small threshold misses the wide crossings
// too (the minimum of v_mL, v_mR medians is 0.0071 at the narrow crossing and 0.0064 at the
// wide one, so no T_L separates them with margin); the seed's 0.5 run still found wide roads.
TEST(ClosedLoop, ASmallJunctionThresholdMissesTheNarrowStreet) {
  ClosedLoopParams p = mission_to(goal_named("wide_to_narrow_left"));
  p.strategy.junction_threshold = 0.005;
  p.timeout_s = 60.0;  // take-off, then 54 m along the wide street: past x = 48
  const MissionSummary s = run_closed_loop(p);
  SCOPED_TRACE(format_summary(s));
  EXPECT_EQ(s.result, MissionResult::kTimeout);
  for (const auto& d : s.decisions) EXPECT_GT(d.position_m.x(), 60.0) << "a junction decision before x = 60";
  EXPECT_GT(s.final_position_m.x(), 60.0);                  // went on east, past the narrow street
  EXPECT_NEAR(s.final_position_m.y(), 102.0, 3.0);          // still in the 20 m street
}

// Every goal of goals.hpp is flown end to end over DDS in tests/integration/uav_mission_test.cpp;
// here only the two above (in process, the quicker loop for changing the navigator).

}  // namespace
}  // namespace argus::nav
