#pragma once
// The binocular head's eyes as cameras (synthetic:stereo_head, and the offline gaze loop that
// stands in for it): what the lens settings of a head state do to an eye's image.
//  - zoom → focal length: fx = zoom_mm · width_px / sensor_width_mm (centred principal point),
//  - aperture → exposure: brightness · (reference_f_number / N)², saturating at 255 (the hill
//    the aperture control of seed 001 §3.1 climbs),
//  - focus, zoom and aperture → defocus through a thin lens (common/world/thin_lens.hpp), when
//    on: the lens of seed 001 §3 that the auto-focus sets.
// Pure (given the renderer), deterministic. Not modelled: focus breathing (the field of view
// stays f / pitch while the thin lens images at v(s) = f / (1 − f/s), 8 % further at 75 mm
// focused at 1 m), lens distortion and vignetting.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <optional>

#include "common/world/renderer.hpp"
#include "common/world/status.hpp"
#include "common/world/thin_lens.hpp"
#include "camera_source.pb.h"

namespace argus::camera {

struct EyeOptics {
  int width_px = 320;
  int height_px = 240;
  double sensor_width_mm = 8.8;
  /// Exposure 1 at this f-number; 0 = no exposure model (gain 1).
  double reference_f_number = 0.0;
  /// Scene illumination: `brightness` until `brightness_change_s` [s] (< 0 = never), then
  /// `brightness_after`.
  double brightness = 1.0;
  double brightness_change_s = -1.0;
  double brightness_after = 1.0;
  /// Defocus through the thin lens; none = pinhole frames.
  std::optional<world::DefocusParams> defocus;
};

/// A head state's lens settings (head_plant.hpp's LensState, idl HeadState).
struct EyeLens {
  double zoom_mm = 25.0;
  double focus_dioptre = 0.0;  ///< 1 / focused distance, 0 = infinity
  double aperture_f_number = 4.0;
};

/// The eyes' optics of a synthetic:stereo_head config (the image size from world_camera).
[[nodiscard]] EyeOptics eye_optics(const config::CameraSourceConfig& cfg);

/// The pinhole intrinsics at a zoom. A NaN or non-positive zoom gives an invalid camera, which
/// the renderer refuses (kBadIntrinsics).
[[nodiscard]] world::PinholeCamera eye_camera(const EyeOptics& optics, double zoom_mm);
/// The exposure gain at an aperture and time (1 without the exposure model).
[[nodiscard]] double eye_exposure_gain(const EyeOptics& optics, double aperture_f_number, double t_s);
/// The thin lens of the settings: f = zoom, N = aperture, pitch = sensor width / width.
[[nodiscard]] world::ThinLens eye_thin_lens(const EyeOptics& optics, const EyeLens& lens);

/// Renders eye images: the pinhole frame, defocused (when on), exposed. Keeps its buffers.
class EyeRenderer {
 public:
  /// Throws argus::Error (usage) for invalid defocus params.
  explicit EyeRenderer(const EyeOptics& optics);

  /// One eye at `T_world_camera` with `lens`, at time t_s, into `out` (CV_8UC3). On a non-kOk
  /// status (the renderer's, or the thin lens' check for settings it cannot image) `out` is
  /// not written.
  [[nodiscard]] world::Status render(world::Renderer& renderer, const Eigen::Isometry3d& T_world_camera,
                                     const EyeLens& lens, double t_s, cv::Mat& out);

  [[nodiscard]] const EyeOptics& optics() const { return optics_; }
  /// The largest circle of confusion [px] of the last defocused frame (0 without defocus).
  [[nodiscard]] double last_max_blur_px() const { return defocus_ ? defocus_->last_max_blur_px() : 0.0; }

 private:
  EyeOptics optics_;
  std::optional<world::Defocus> defocus_;
  cv::Mat pinhole_, depth_, through_lens_;
};

}  // namespace argus::camera
