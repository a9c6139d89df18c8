#pragma once
// Geometry helpers over Eigen. Frames: T_a_b maps coordinates in frame b to frame a.

#include <Eigen/Geometry>

namespace argus::geometry {

[[nodiscard]] constexpr double deg_to_rad(double deg) { return deg * 0.017453292519943295; }
[[nodiscard]] constexpr double rad_to_deg(double rad) { return rad * 57.29577951308232; }

/// Rotation of Z-Y-X (yaw, pitch, roll) Euler angles [rad]: R = Rz(yaw) Ry(pitch) Rx(roll).
[[nodiscard]] Eigen::Quaterniond quaternion_from_rpy(double roll_rad, double pitch_rad,
                                                     double yaw_rad);

}  // namespace argus::geometry
