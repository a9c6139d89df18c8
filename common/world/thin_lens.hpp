#pragma once
// The lens of a simulated camera: a thin lens of focal length f, f-number N, focused at a
// distance s, in front of a sensor of square pixels. What the renderer (renderer.hpp) draws is
// a pinhole image, sharp at every depth; Defocus blurs it as that lens would, pixel by pixel
// from the depth buffer, so that a focus or aperture command changes what the camera sees
// (seed 001 §3: the head's motorised lens, whose focus the auto-focus sets and whose sharpness
// the Tenengrad search of §3.2 maximises).
//
// Thin-lens optics (any optics text, e.g. Hecht §5.2). A point at depth z (along the optical
// axis) is imaged at v(z) = f z / (z − f); the sensor sits at v(s). Its light through the
// aperture of diameter A = f / N spreads on the sensor over a circle of diameter
//     c(z) = A · v(s) · |1/s − 1/z|,        v(s) = f / (1 − f/s)           (1)
// (similar triangles between the aperture and the cone converging at v(z)). Linear in the
// difference of the dioptres 1/s − 1/z, which is why the focus is kept in dioptres: 0 = the
// lens focused at infinity, c(z) = A f / z. The depth of field for an acceptable circle c0 is
// the band of dioptres |1/s − 1/z| <= c0 / (A v(s)).
//
// The blur of a circle of diameter c is drawn as a Gaussian of the circle's second moment:
// a uniform disc of radius r has a variance of r²/4 per axis, so σ = c / 4. Each pixel takes
// its σ from its own depth and blends the two nearest of a few whole-image Gaussian blurs with
// the weights that give the blend its σ² (the second moment of a mixture is the weighted sum)
// (a "gather" approximation: a sharp object in front of a blurred background keeps a sharp
// edge while the background behind it picks up some of the object's colour; the true partial
// occlusion at a depth edge is not modelled). Deterministic: fixed levels, OpenCV's bit-exact
// 8-bit Gaussian, integer blending.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "common/world/status.hpp"

namespace argus::world {

struct ThinLens {
  double focal_length_mm = 25.0;
  double f_number = 4.0;
  /// 1 / the focused distance [1/m]; 0 = focused at infinity. >= 0.
  double focus_dioptre = 0.0;
  /// Side of a sensor pixel [mm] (the sensor's width / the image's width in pixels).
  double pixel_pitch_mm = 0.01375;
};

/// kOk; kNonFinite; kInvalidArgument for f, N or the pitch not > 0, a negative focus, or a
/// focus distance not beyond the focal length (1/s >= 1/f: no real image).
[[nodiscard]] Status check(const ThinLens& lens);

/// Eq. (1): the circle of confusion [px] of a point at `depth_m` (+inf allowed). 0 for an
/// invalid lens or a depth not > 0 (check() first).
[[nodiscard]] double blur_circle_px(const ThinLens& lens, double depth_m);

struct DepthOfField {
  double near_m = 0.0;
  double far_m = 0.0;  ///< +inf beyond the hyperfocal distance
};

/// The distances whose circle of confusion is at most `acceptable_circle_px` (0 for both on an
/// invalid lens or a circle not > 0).
[[nodiscard]] DepthOfField depth_of_field(const ThinLens& lens, double acceptable_circle_px);

/// Whether `depth_m` lies within the depth of field.
[[nodiscard]] bool in_depth_of_field(const ThinLens& lens, double acceptable_circle_px, double depth_m);

/// Image brightness through an aperture: the light goes as 1/N², so the gain relative to an
/// exposure of `brightness` at `reference_f_number` is brightness · (reference / N)². 1 when
/// the reference is 0 (no exposure model) or N is not a finite positive number.
[[nodiscard]] double exposure_gain(double reference_f_number, double f_number, double brightness);

/// The largest circle of confusion Defocus draws [px] (its widest Gaussian: σ = 8 px).
inline constexpr double kMaxBlurPx = 32.0;

struct DefocusParams {
  /// Circles of confusion are clipped at this diameter [px] (a lens focused at 1 m looking at
  /// the sky would otherwise blur the frame into one colour at a cost without bound).
  /// In (0, kMaxBlurPx].
  double max_blur_px = 24.0;
};

/// Throws argus::Error (usage) for params out of range.
void validate(const DefocusParams& params);

/// Blurs rendered frames as a thin lens would. Keeps its level images between calls: no
/// allocation per frame once the size is stable. Not thread-safe.
class Defocus {
 public:
  explicit Defocus(const DefocusParams& params = {});

  /// `sharp` (CV_8UC3, the renderer's pinhole image) and `depth_m` (CV_32FC1 of the same
  /// size, +inf for sky) → `out` (CV_8UC3; may be `sharp` itself: every level is made before
  /// the first output pixel is written, and each output pixel reads only its own pixel of the
  /// frame). On a non-kOk status `out` is not written: kBadImageSize for an empty image, a
  /// wrong type or mismatched sizes, otherwise check(lens). A depth that is NaN or not > 0
  /// counts as in focus.
  [[nodiscard]] Status apply(const cv::Mat& sharp, const cv::Mat& depth_m, const ThinLens& lens, cv::Mat& out);

  /// The largest circle of confusion [px] of the last apply() (after clipping; 0 after a
  /// refused one).
  [[nodiscard]] double last_max_blur_px() const { return last_max_blur_px_; }

 private:
  struct Blend {
    uint8_t lower = 0;    ///< the level below
    uint8_t upper = 0;    ///< the level above (= lower when the weight is 0)
    uint16_t weight = 0;  ///< of the level above, in 1/256
  };
  DefocusParams params_;
  cv::Mat sigma_q_;                 ///< CV_16UC1, the Gaussian σ of every pixel in 1/64 px
  std::vector<Blend> lut_;           ///< per quantised σ
  std::vector<uint16_t> weights_;    ///< a row's weights of the upper level, per channel
  std::vector<cv::Mat> levels_;      ///< levels_[k] = the frame blurred with the k-th σ
  cv::Mat half_, half_blurred_;
  double last_max_blur_px_ = 0.0;
};

}  // namespace argus::world
