#include "services/camera_source/core/world_view.hpp"

namespace argus::camera {

WorldView::WorldView(const WorldViewParams& params)
    : params_(params),
      world_(std::make_unique<world::World>(params.world)),
      renderer_(std::make_unique<world::Renderer>(*world_, world::render_params(params.world))),
      camera_(world::pinhole_from_hfov(params.width_px, params.height_px, params.hfov_rad)) {}

bool WorldView::render(const Eigen::Isometry3d& T_world_ref, double t_s, cv::Mat& bgr,
                       std::string* error) {
  return render_camera(T_world_camera(T_world_ref), camera_, t_s, bgr, error);
}

bool WorldView::render_camera(const Eigen::Isometry3d& T_world_camera, const world::PinholeCamera& camera,
                              double t_s, cv::Mat& bgr, std::string* error, cv::Mat* depth_m) {
  const world::Status st = renderer_->render(T_world_camera, camera, t_s, bgr, depth_m);
  if (st == world::Status::kOk) return true;
  if (error != nullptr) *error = "cannot render: " + std::string(world::to_string(st));
  return false;
}

}  // namespace argus::camera
