#pragma once
// What every navigation strategy of argus-nav sees and answers (seed 002 flow_junction, seed 000
// egomotion_sensors), independent of DDS: the node converts vehicle/state and camera/image into
// these, calls the strategy once per frame, and turns the Command into a vehicle/nav_command
// stamped with the frame's stamp (DESIGN.md §3, exact-stamp matching).
//
// Frames: world x east, y north, z up [m]; yaw about +z from +x (east), counter-clockwise
// positive; body x forward, y left, z up (as idl/vehicle.idl).

#include <Eigen/Core>

#include <cstdint>

namespace argus::nav {

/// The vehicle state matched to a frame (same stamp).
struct VehicleView {
  int64_t stamp_ns = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_world_mps = Eigen::Vector3d::Zero();
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  bool landed = false;
  bool collided = false;
};

/// The forward camera: pinhole intrinsics [px] and its mounting on the body.
struct ForwardCamera {
  int width_px = 640;
  int height_px = 480;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double mount_forward_m = 0.2;  ///< along body x
  double pitch_down_rad = 0.0;   ///< optical axis below the body x axis
};

/// The destination of a mission, on the ground.
struct Goal {
  double x_m = 0.0;
  double y_m = 0.0;
};

enum class CommandMode { kHold, kFly, kLand };

/// One answer per frame: the outer-loop references of the vehicle (vehicle.idl NavCommand).
struct Command {
  CommandMode mode = CommandMode::kHold;
  double yaw_ref_rad = 0.0;         ///< heading reference ψ_r (world)
  double forward_speed_mps = 0.0;   ///< along the heading, horizontal
  bool hold_altitude = true;        ///< true: altitude_m is the reference; false: vertical speed
  double altitude_m = 10.0;
  double vertical_speed_mps = 0.0;
};

}  // namespace argus::nav
