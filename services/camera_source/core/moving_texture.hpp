#pragma once
// The synthetic moving-texture scene: a seeded, tileable 1/f ("pink") noise texture at many
// scales, moved by a known similarity motion per frame, so that optical flow, trackers and
// transports can be checked against the truth. Deterministic: same params, same frames,
// byte for byte, on every machine.

#include <opencv2/core.hpp>

#include <cstdint>

namespace argus::camera {

struct MovingTextureParams {
  int width_px = 640;
  int height_px = 480;
  uint64_t seed = 1;
  double vx_px_per_frame = 1.0;  ///< image translation per frame
  double vy_px_per_frame = 0.5;
  double rotation_rad_per_frame = 0.0;  ///< about the image centre, positive = clockwise on screen
  double scale_per_frame = 1.0;         ///< zoom factor per frame about the image centre
  double noise_stddev = 0.0;            ///< additive Gaussian noise [grey levels]
  bool colour = true;
};

/// 2x3 affine map from texture coordinates to image coordinates of frame `k`: a point of the
/// texture seen at image position x in frame 0 is at A_k * [x; 1] in frame k:
///   A_k x = c + s^k R(k*theta) (x - c) + k v,   c = image centre.
[[nodiscard]] cv::Matx23d moving_texture_motion(const MovingTextureParams& p, int64_t k);

class MovingTexture {
 public:
  explicit MovingTexture(const MovingTextureParams& params);

  /// Renders frame `k` into `out` (CV_8UC3 BGR, or CV_8UC1 when !colour); `out` is reused.
  void render(int64_t k, cv::Mat& out) const;
  [[nodiscard]] const MovingTextureParams& params() const { return params_; }
  /// The tileable texture (same type as the frames).
  [[nodiscard]] const cv::Mat& texture() const { return texture_; }

 private:
  MovingTextureParams params_;
  cv::Mat texture_;
};

/// A tileable texture of `size` x `size` pixels (size a power of two): white noise shaped to
/// a 1/f^beta amplitude spectrum by the DFT, so it has detail at every scale and wraps
/// seamlessly. 8-bit, `channels` 1 or 3, contrast-stretched to [0, 255].
[[nodiscard]] cv::Mat make_pink_noise_texture(int size, int channels, uint64_t seed, double beta);

}  // namespace argus::camera
