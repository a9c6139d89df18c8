#pragma once
// Goal points of the uav_mission scenario in the default city (world seed 1), each with the
// start pose it is flown from. City layout (world.proto): street k along each axis has width
// 8, 8, 20 m cycled, centred at 0, 48, 102, 156, 204, 258 m; street 0 along x (y = 0) is the
// south EDGE of the city (buildings on its north side only).
//
// The default start (20, 0) facing east is on that edge street: there the seed's Table 4
// never sees a junction (the open south side keeps v_mR ten times below v_mL, ratio ≈ 10 >
// 1.5, measured), so from it only the straight goal works. Turning goals start at (20, 102)
// facing east, in the 20 m street y = 102 (buildings on both sides, like seed 002 Figs. 11-14).

#include <array>
#include <string_view>

#include "services/uav_navigator/core/types.hpp"

namespace argus::nav {

struct NamedGoal {
  std::string_view name;
  Goal start;               ///< take-off point (x, y) [m]
  double start_yaw_rad;     ///< heading at take-off (0 = east)
  Goal goal;
  std::string_view route;   ///< what the flight does (measured, closed_loop_test.cpp)
};

inline constexpr std::array<NamedGoal, 6> kCityGoals = {{
    {"east_street0", {20, 0}, 0.0, {75.0, 0.0}, "default start: straight along the 8 m edge street 0"},
    {"wide_to_narrow_left", {20, 102}, 0.0, {48.0, 130.0}, "20 m street y=102, left into the 8 m street x=48"},
    {"wide_to_narrow_right", {20, 102}, 0.0, {48.0, 75.0}, "20 m street y=102, right into the 8 m street x=48"},
    {"wide_to_wide_left", {20, 102}, 0.0, {102.0, 135.0}, "straight past x=48, left into the 20 m street x=102"},
    {"wide_straight", {20, 102}, 0.0, {180.0, 102.0}, "straight along the 20 m street y=102 past three junctions"},
    {"far_narrow_right", {20, 102}, 0.0, {156.0, 75.0},
     "straight past x=48 and x=102, right into the 8 m street x=156"},
}};

}  // namespace argus::nav
