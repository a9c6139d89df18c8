#include "services/camera_source/core/eye_optics.hpp"

namespace argus::camera {

EyeOptics eye_optics(const config::CameraSourceConfig& cfg) {
  const auto& c = cfg.stereo_head();
  EyeOptics o;
  o.width_px = static_cast<int>(cfg.world_camera().width_px());
  o.height_px = static_cast<int>(cfg.world_camera().height_px());
  o.sensor_width_mm = c.sensor_width_mm();
  o.reference_f_number = c.reference_f_number();
  o.brightness = c.brightness();
  o.brightness_change_s = c.brightness_change_s();
  o.brightness_after = c.brightness_after();
  if (c.defocus()) o.defocus = world::DefocusParams{.max_blur_px = c.max_blur_px()};
  return o;
}

world::PinholeCamera eye_camera(const EyeOptics& optics, double zoom_mm) {
  world::PinholeCamera k;
  k.width_px = optics.width_px;
  k.height_px = optics.height_px;
  k.fx_px = k.fy_px = zoom_mm * optics.width_px / optics.sensor_width_mm;
  k.cx_px = 0.5 * (optics.width_px - 1);
  k.cy_px = 0.5 * (optics.height_px - 1);
  return k;
}

double eye_exposure_gain(const EyeOptics& optics, double aperture_f_number, double t_s) {
  const double brightness = optics.brightness_change_s >= 0.0 && t_s >= optics.brightness_change_s
                                ? optics.brightness_after
                                : optics.brightness;
  return world::exposure_gain(optics.reference_f_number, aperture_f_number, brightness);
}

world::ThinLens eye_thin_lens(const EyeOptics& optics, const EyeLens& lens) {
  world::ThinLens t;
  t.focal_length_mm = lens.zoom_mm;
  t.f_number = lens.aperture_f_number;
  t.focus_dioptre = lens.focus_dioptre;
  t.pixel_pitch_mm = optics.sensor_width_mm / optics.width_px;
  return t;
}

EyeRenderer::EyeRenderer(const EyeOptics& optics) : optics_(optics) {
  if (optics.defocus) defocus_.emplace(*optics.defocus);
}

world::Status EyeRenderer::render(world::Renderer& renderer, const Eigen::Isometry3d& T_world_camera,
                                  const EyeLens& lens, double t_s, cv::Mat& out) {
  const world::PinholeCamera cam = eye_camera(optics_, lens.zoom_mm);
  const double gain = eye_exposure_gain(optics_, lens.aperture_f_number, t_s);
  // The lens is checked first: a frame it cannot image is refused before it is rendered.
  const world::ThinLens thin = eye_thin_lens(optics_, lens);
  if (defocus_) {
    const world::Status s = world::check(thin);
    if (s != world::Status::kOk) return s;
  }
  world::Status s = renderer.render(T_world_camera, cam, t_s, pinhole_, defocus_ ? &depth_ : nullptr);
  if (s != world::Status::kOk) return s;
  const cv::Mat* image = &pinhole_;
  if (defocus_) {  // the light through the lens ...
    s = defocus_->apply(pinhole_, depth_, thin, through_lens_);
    if (s != world::Status::kOk) return s;
    image = &through_lens_;
  }
  // ... then the sensor's exposure, saturating at 255.
  if (gain != 1.0) {
    image->convertTo(out, CV_8UC3, gain);
  } else {
    image->copyTo(out);
  }
  return world::Status::kOk;
}

}  // namespace argus::camera
