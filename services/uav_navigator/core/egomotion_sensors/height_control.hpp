#pragma once
// Height control of seed 000 §6.3, Table 4: a directional distance sensor looking down gives
// the (fuzzy) distance to the ground, the egomotion gives the direction of the vertical
// translation t_y (up, zero, down); together they increase, decrease or keep the vertical
// speed, "so as to maintain approximately constant distance to the ground":
//
//   t_y \ ground   near                 medium               far
//   up             no speed change      decrease rising      decrease rising
//   zero           increase rising      no speed change      increase sinking
//   down           increase rising      increase rising      no speed change
//
// What the actions do to the commanded vertical speed v_z [m/s] (up positive), concluded
// from their names: increase rising: v_z += step; increase sinking: v_z −= step; decrease
// rising: v_z −= step but not below 0 (it slows a climb, it does not start a descent; when
// already sinking it changes nothing). v_z is clamped to ±max_vertical_speed_mps.
//
// The seed's camera y axis points down, so "t_y up" is a negative camera t_y. We use the
// level frame (sensors.hpp) and the unit translation direction: up when −t_level.y >
// zero_band, down when < −zero_band, else zero. The seed gives no band.

#include <cstdint>
#include <string_view>

#include "services/uav_navigator/core/egomotion_sensors/fuzzy.hpp"

namespace argus::nav::ego {

enum class VerticalMotion : uint8_t { kUp = 0, kZero = 1, kDown = 2 };
[[nodiscard]] std::string_view to_string(VerticalMotion m);

enum class HeightAction : uint8_t {
  kNoChange = 0,
  kIncreaseRising = 1,
  kDecreaseRising = 2,
  kIncreaseSinking = 3
};
[[nodiscard]] std::string_view to_string(HeightAction a);

struct HeightParams {
  /// |vertical component of the unit translation direction| up to which t_y counts as
  /// zero [-]; 0.1 is a climb or descent angle of about 6°. In [0, 1).
  double zero_band = 0.1;
  /// Change of the vertical speed per decision [m/s], > 0.
  double speed_step_mps = 0.1;
  /// |v_z| limit [m/s], > 0.
  double max_vertical_speed_mps = 0.5;
  /// Fuzzy classes of the height above ground [m]: by default around 1.5 m, the height for
  /// the obstacle course (its ceiling section is 3 m high). A mission at 10 m sets these.
  FuzzyParams ground = {1.0, 1.3, 1.7, 2.2};
};

void validate(const HeightParams& params);

/// Direction of t_y from the vertical component (up positive) of the unit translation.
[[nodiscard]] VerticalMotion vertical_motion(double t_up, double zero_band);

/// seed 000 Table 4.
[[nodiscard]] HeightAction height_action(VerticalMotion ty, DistanceClass ground);

/// The new commanded vertical speed [m/s] after `action` (see file comment).
[[nodiscard]] double apply_height_action(double vertical_speed_mps, HeightAction action,
                                         const HeightParams& params);

}  // namespace argus::nav::ego
