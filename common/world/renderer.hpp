#pragma once
// Software renderer of the synthetic world: draws the scene at time t from a pinhole camera
// at any pose into a BGR8 image (and optionally a depth image). Single-threaded scanline
// rasterisation of textured quads with a z-buffer and perspective-correct, mip-mapped
// texture coordinates; sky where nothing is hit. No allocation per frame once the output
// size is stable. Deterministic: the same world, pose, intrinsics, time and params give
// byte-identical images.
//
// Camera frame (as OpenCV): x right, y down, z forward (optical axis). T_world_camera maps
// camera coordinates to world coordinates: X_world = R * X_camera + t, t = camera centre.
// Pixel (u, v) has its centre at integer coordinates: a camera point X projects to
//   u = fx * X.x / X.z + cx,   v = fy * X.y / X.z + cy.
// A pixel is drawn by a surface when its centre falls inside the surface's projection.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "common/world/status.hpp"
#include "common/world/texture.hpp"
#include "common/world/world.hpp"

namespace argus::world {

/// Largest accepted image side [px].
inline constexpr int kMaxImageSide = 8192;

/// Pinhole intrinsics [px] of an undistorted image of width_px x height_px.
struct PinholeCamera {
  double fx_px = 500.0;
  double fy_px = 500.0;
  double cx_px = 319.5;
  double cy_px = 239.5;
  int width_px = 640;
  int height_px = 480;
};

/// Intrinsics for a horizontal field of view [rad], square pixels, centred principal point.
[[nodiscard]] PinholeCamera pinhole_from_hfov(int width_px, int height_px, double hfov_rad);

struct RenderParams {
  double noise_stddev = 0.0;   ///< additive noise per channel [grey levels], 0 = none
  double exposure_gain = 1.0;  ///< multiplies each channel, saturating at 255
  double near_clip_m = 0.05;   ///< geometry with camera z below this is clipped away [m]
};

/// RenderParams from WorldConfig.render (defaults in world.proto).
[[nodiscard]] RenderParams render_params(const config::WorldConfig& config);

/// T_world_camera of a camera at `position_m` whose optical axis points along the world
/// heading `yaw_rad` (from +x towards +y), tilted down by `pitch_down_rad`, rolled by
/// `roll_rad` about the optical axis (positive: image turns clockwise). yaw = pitch = roll =
/// 0: looking along +x, image x = world -y, image y = world -z.
[[nodiscard]] Eigen::Isometry3d camera_pose(const Eigen::Vector3d& position_m, double yaw_rad,
                                            double pitch_down_rad, double roll_rad = 0.0);

class Renderer {
 public:
  /// Keeps a reference to `world` (it must outlive the renderer) and precomputes textures and
  /// the static geometry. Throws argus::usage_error when `params` are out of range (noise
  /// outside [0, 64], gain outside [0, 16], near clip not in (0, 10]).
  Renderer(const World& world, const RenderParams& params);

  /// Renders the world at time t_s seen from T_world_camera with intrinsics `camera` into
  /// `bgr` (CV_8UC3, reallocated only when the size or type differs) and, when `depth_m` is
  /// not null, the depth along the camera z axis into *depth_m (CV_32FC1, +inf for sky).
  /// On a non-kOk status the outputs are left unchanged: kBadImageSize (a side not in
  /// [1, kMaxImageSide]), kBadIntrinsics, kNonFinite (pose or time), kBadPose.
  [[nodiscard]] Status render(const Eigen::Isometry3d& T_world_camera, const PinholeCamera& camera,
                              double t_s, cv::Mat& bgr, cv::Mat* depth_m = nullptr);

  [[nodiscard]] const RenderParams& params() const { return params_; }
  [[nodiscard]] const TextureSet& textures() const { return textures_; }

  /// A textured planar quadrilateral: corners c[0..3] in order, c[1] - c[0] along the
  /// texture u axis, c[3] - c[0] along v; the front side is (c1 - c0) x (c3 - c0). The tint
  /// includes the fixed sun lighting of the face.
  struct Quad {
    Eigen::Vector3d corner[4];
    Eigen::Vector3d unit_u, unit_v, normal;
    double u_offset_m = 0.0, v_offset_m = 0.0;  ///< texture coordinate of corner[0] [m]
    Material material = Material::kConcrete;
    Tint tint = Tint::Ones();
  };

 private:
  struct Item {
    float key;
    uint32_t index;
  };
  void add_box(const Box& box, std::vector<Quad>& out) const;
  void draw(const Quad& q, const Eigen::Matrix3d& R_cw, const Eigen::Vector3d& t_wc,
            const PinholeCamera& cam, cv::Mat& bgr);
  void sort_and_draw(const std::vector<Quad>& quads, std::vector<Item>& items,
                     const Eigen::Matrix3d& R_cw, const Eigen::Vector3d& t_wc,
                     const PinholeCamera& cam, cv::Mat& bgr, bool boxes);
  void finish(const Eigen::Matrix3d& R_wc, const PinholeCamera& cam, double t_s, cv::Mat& bgr);

  const World& world_;
  RenderParams params_;
  TextureSet textures_;
  std::vector<Quad> box_quads_, ground_quads_, mover_quads_;
  std::vector<Item> box_items_, ground_items_;
  std::vector<MoverState> movers_;
  std::vector<float> inv_depth_;  ///< 1 / z per pixel, 0 = nothing drawn
  /// Per image column, for the sky in finish(): the x-dependent terms of the view ray.
  struct SkyColumn {
    float dz;   ///< world z of the ray (x_n, y_n, 1), the part linear in the column
    float xn2;  ///< x_n^2
  };
  std::vector<SkyColumn> sky_columns_;
  uint8_t gain_lut_[256] = {};
};

}  // namespace argus::world
