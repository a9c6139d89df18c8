#pragma once
// A camera in the synthetic world (common/world): its image size, field of view and its pose
// relative to a reference frame (the world for a fixed camera, the vehicle body for a mounted
// one). Renders what it sees given the reference's world pose and the time. Pure.

#include <opencv2/core.hpp>

#include <memory>

#include "common/world/renderer.hpp"
#include "common/world/world.hpp"
#include "world.pb.h"

namespace argus::camera {

struct WorldViewParams {
  config::WorldConfig world;
  int width_px = 640;
  int height_px = 480;
  double hfov_rad = 1.0471975511965976;  // 60 deg
  /// Camera pose in the reference frame (x forward, y left, z up), optical frame x right,
  /// y down, z forward: world::camera_pose(offset, yaw, pitch_down, roll).
  Eigen::Isometry3d T_ref_camera = Eigen::Isometry3d::Identity();
};

class WorldView {
 public:
  /// Builds the world and its textures (about 0.15 s). Throws argus::Error (usage) for an
  /// inconsistent world config.
  explicit WorldView(const WorldViewParams& params);

  [[nodiscard]] Eigen::Isometry3d T_world_camera(const Eigen::Isometry3d& T_world_ref) const {
    return T_world_ref * params_.T_ref_camera;
  }
  /// Renders into `bgr`; false (and `error` set) for a pose or time that cannot be rendered
  /// (NaN, not a rotation), leaving `bgr` as it was.
  bool render(const Eigen::Isometry3d& T_world_ref, double t_s, cv::Mat& bgr, std::string* error);
  /// As render(), from a camera pose given in the world and other intrinsics (an eye of the
  /// head, whose pose and zoom change every frame), and the depth along the optical axis into
  /// *depth_m when it is not null (CV_32FC1, +inf for sky; world/renderer.hpp).
  bool render_camera(const Eigen::Isometry3d& T_world_camera, const world::PinholeCamera& camera, double t_s,
                     cv::Mat& bgr, std::string* error, cv::Mat* depth_m = nullptr);
  [[nodiscard]] const world::PinholeCamera& camera() const { return camera_; }
  [[nodiscard]] const world::World& world() const { return *world_; }
  [[nodiscard]] world::Renderer& renderer() { return *renderer_; }

 private:
  WorldViewParams params_;
  std::unique_ptr<world::World> world_;
  std::unique_ptr<world::Renderer> renderer_;
  world::PinholeCamera camera_;
};

}  // namespace argus::camera
