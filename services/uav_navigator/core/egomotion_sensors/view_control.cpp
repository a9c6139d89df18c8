#include "services/uav_navigator/core/egomotion_sensors/view_control.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace argus::nav::ego {

double wrap_angle_rad(double a) {
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [-π, π]
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

double direction_azimuth_rad(Direction d, double heading_azimuth_rad, const SensorGeometry& g) {
  return heading_azimuth_rad + g.horizontal[static_cast<std::size_t>(d)].azimuth_rad;
}

double yaw_reference_rad(double vehicle_yaw_rad, double azimuth_rad, double max_yaw_offset_rad) {
  const double offset = std::clamp(azimuth_rad, -max_yaw_offset_rad, max_yaw_offset_rad);
  return wrap_angle_rad(vehicle_yaw_rad - offset);
}

Direction direction_towards(double goal_azimuth_rad, double heading_azimuth_rad,
                            const SensorGeometry& g) {
  int best = static_cast<int>(Direction::kForward);
  double best_err = INFINITY;
  for (int d = 0; d < kDirectionCount; ++d) {
    const double err = std::abs(wrap_angle_rad(
        goal_azimuth_rad - direction_azimuth_rad(static_cast<Direction>(d), heading_azimuth_rad, g)));
    if (err < best_err) {
      best_err = err;
      best = d;
    }
  }
  return static_cast<Direction>(best);
}

}  // namespace argus::nav::ego
