#pragma once
// View control of seed 000 §6.3: "the camera is always looking in the direction of flight".
// The camera is fixed on the body, so the vehicle yaws towards the chosen flight direction.
// The seed sets a yaw speed; the argus Command carries a yaw reference, so the reference is
// the current yaw plus the azimuth of the chosen direction (the centre of its sensor, shifted
// by the heading offset), limited to ± max_yaw_offset_rad per decision.
//
// Sign: azimuths are positive to the right (image x), world yaw is counter-clockwise positive
// (types.hpp), so a direction to the right lowers the yaw.

#include "services/uav_navigator/core/egomotion_sensors/sensors.hpp"
#include "services/uav_navigator/core/egomotion_sensors/vote.hpp"

namespace argus::nav::ego {

/// Wraps an angle to (-π, π].
[[nodiscard]] double wrap_angle_rad(double a);

/// Azimuth [rad, positive right] of flight direction `d`: its sensor's centre plus the
/// heading offset.
[[nodiscard]] double direction_azimuth_rad(Direction d, double heading_azimuth_rad,
                                           const SensorGeometry& geometry);

/// Yaw reference [rad, world, wrapped] that turns the camera towards `azimuth_rad`.
[[nodiscard]] double yaw_reference_rad(double vehicle_yaw_rad, double azimuth_rad,
                                       double max_yaw_offset_rad);

/// The direction whose azimuth is nearest the goal bearing (azimuth [rad, positive right]
/// relative to the optical axis); beyond the outer directions, the outer one.
[[nodiscard]] Direction direction_towards(double goal_azimuth_rad, double heading_azimuth_rad,
                                          const SensorGeometry& geometry);

}  // namespace argus::nav::ego
