#pragma once
// The egomotion_sensors mission of issue 8 (seed 000 §6): the OBSTACLE_COURSE world (a 60 m
// corridor 10 m wide with walls, pillars, a ceiling section at 3 m, a frontal obstacle
// leaving a gap on the +y side at x = 45 m, and an object crossing at x = 32 m), flown from
// its entrance to a goal at its far end by the egomotion_sensors strategy.
//
// Heights: seed 000 does not fly at seed 002's 10 m (the walls are 6 m and the ceiling section
// 3 m high); the take-off and cruise altitude is 1.5 m, the middle of the ground classes of
// HeightParams (Table 4 keeps it there). Goal: (57, 3) m, beyond the frontal obstacle on the
// line of its gap, so that the approach phase (head straight for the goal inside 10 m, no
// vision, core/mission) starts once the obstacle is passed.

#include "services/uav_navigator/offline/closed_loop.hpp"

namespace argus::nav {

[[nodiscard]] inline ClosedLoopParams obstacle_course_mission() {
  ClosedLoopParams p;
  p.world.set_scene(config::WorldConfig::OBSTACLE_COURSE);
  p.strategy_kind = StrategyKind::kEgomotionSensors;
  p.start_position_m = {2.0, 0.0, 0.0};
  p.start_yaw_rad = 0.0;
  p.takeoff_altitude_m = 1.5;
  p.mission.cruise_altitude_m = 1.5;
  p.goal = {57.0, 3.0};
  p.timeout_s = 240.0;
  return p;
}

}  // namespace argus::nav
