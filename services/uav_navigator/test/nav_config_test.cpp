// argus-nav's config mapping: the proto defaults are the libraries' defaults, goals resolve by
// name with clear errors, and a state with NaN is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "common/core/error.hpp"
#include "services/uav_navigator/node.hpp"

namespace argus::nav {
namespace {

TEST(NavConfig, ProtoDefaultsAreTheLibraryDefaults) {
  config::UavNavigatorConfig cfg;
  const MissionParams m = mission_params(cfg), m0;
  EXPECT_EQ(m.cruise_altitude_m, m0.cruise_altitude_m);
  EXPECT_EQ(m.approach_radius_m, m0.approach_radius_m);
  EXPECT_EQ(m.land_radius_m, m0.land_radius_m);
  EXPECT_EQ(m.approach_speed_mps, m0.approach_speed_mps);
  const FlowJunctionParams f = flow_junction_params(cfg), f0;
  EXPECT_EQ(f.cruise_speed_mps, f0.cruise_speed_mps);
  EXPECT_EQ(f.junction_threshold, f0.junction_threshold);
  EXPECT_EQ(f.junction_ratio_limit, f0.junction_ratio_limit);
  EXPECT_EQ(f.flow_frame_gap, f0.flow_frame_gap);
  EXPECT_EQ(f.hs.alpha, f0.hs.alpha);
  EXPECT_EQ(f.hs.iterations, f0.hs.iterations);
  EXPECT_EQ(f.statistics_median, f0.statistics_median);
  EXPECT_EQ(f.turn_advance_m, f0.turn_advance_m);
  EXPECT_EQ(f.decision_lookahead_m, f0.decision_lookahead_m);
  EXPECT_EQ(f.accumulate_yaw, f0.accumulate_yaw);
  EXPECT_EQ(f.cruise_altitude_m, f0.cruise_altitude_m);
  const ego::EgomotionSensorsParams e = egomotion_params(cfg), e0;
  EXPECT_EQ(e.direction_speed_mps, e0.direction_speed_mps);
}

TEST(NavConfig, GoalsResolveByNameOrAreErrorsThatSayWhatToDo) {
  config::UavNavigatorConfig cfg;
  EXPECT_THROW((void)goal_of(cfg), Error);  // no destination at all
  auto* g = cfg.add_goals();
  g->set_name("a");
  g->set_x_m(48);
  g->set_y_m(130);
  cfg.set_goal_name("a");
  EXPECT_EQ(goal_of(cfg).x_m, 48);
  EXPECT_EQ(goal_of(cfg).y_m, 130);
  cfg.set_goal_name("b");
  try {
    (void)goal_of(cfg);
    FAIL() << "an unknown goal name must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'b' is not among `goals` (a)"), std::string::npos) << e.what();
  }
  cfg.set_goal_name("");
  cfg.mutable_goal()->set_x_m(NAN);
  EXPECT_THROW((void)goal_of(cfg), Error);
}

TEST(NavConfig, StatesWithNanAreRefused) {
  msg::VehicleState s;
  VehicleView v;
  EXPECT_TRUE(view_of(s, v));
  s.euler_rpy_rad().z(NAN);
  EXPECT_FALSE(view_of(s, v));
}

TEST(NavConfig, CommandsKeepTheirMode) {
  msg::NavCommand m;
  Command c;
  c.mode = CommandMode::kLand;
  to_msg(c, m);
  EXPECT_EQ(m.mode(), msg::NAV_LAND);
  c.mode = CommandMode::kFly;
  c.forward_speed_mps = 1.0;
  to_msg(c, m);
  EXPECT_EQ(m.mode(), msg::NAV_FLY);
  EXPECT_EQ(m.forward_speed_mps(), 1.0);
}

}  // namespace
}  // namespace argus::nav
