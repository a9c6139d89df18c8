#include "services/camera_source/core/moving_texture.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace argus::camera {
namespace {

// Texture side: a power of two (fast DFT) well larger than the frame, so the tiling period is
// not obvious in a frame.
int texture_size_for(int width, int height) {
  int s = 256;
  while (s < 2 * std::max(width, height) && s < 4096) s *= 2;
  return s;
}

cv::Mat pink_noise_plane(int size, cv::RNG& rng, double beta) {
  cv::Mat noise(size, size, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat spectrum;
  cv::dft(noise, spectrum, cv::DFT_COMPLEX_OUTPUT);
  for (int y = 0; y < size; ++y) {
    const int fy = y <= size / 2 ? y : y - size;
    auto* row = spectrum.ptr<cv::Vec2f>(y);
    for (int x = 0; x < size; ++x) {
      const int fx = x <= size / 2 ? x : x - size;
      const double f = std::sqrt(static_cast<double>(fx * fx + fy * fy));
      // Drop the DC term; 1/f^beta elsewhere. Frequencies below 2 cycles per texture are
      // damped so that no single blob fills the frame.
      const double gain = f < 1e-9 ? 0.0 : std::pow(f, -beta) * (f < 2.0 ? 0.5 : 1.0);
      row[x] *= static_cast<float>(gain);
    }
  }
  cv::Mat plane;
  cv::idft(spectrum, plane, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  return plane;
}

}  // namespace

cv::Mat make_pink_noise_texture(int size, int channels, uint64_t seed, double beta) {
  CV_Assert(size > 0 && (size & (size - 1)) == 0 && (channels == 1 || channels == 3));
  cv::RNG rng(seed);
  std::vector<cv::Mat> planes;
  for (int c = 0; c < channels; ++c) planes.push_back(pink_noise_plane(size, rng, beta));
  if (channels == 3) {
    // Correlated channels look like a natural scene rather than confetti.
    cv::Mat common = planes[0].clone();
    for (int c = 0; c < 3; ++c) planes[static_cast<size_t>(c)] = 0.7 * common + 0.5 * planes[static_cast<size_t>(c)];
  }
  cv::Mat merged;
  cv::merge(planes, merged);
  // Robust contrast stretch: mean +- 3 sigma to [0, 255].
  cv::Scalar mean, stddev;
  cv::meanStdDev(merged.reshape(1), mean, stddev);
  const double lo = mean[0] - 3.0 * stddev[0];
  const double hi = mean[0] + 3.0 * stddev[0];
  cv::Mat out;
  merged.convertTo(out, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  return out;
}

cv::Matx23d moving_texture_motion(const MovingTextureParams& p, int64_t k) {
  const double kd = static_cast<double>(k);
  const double s = std::pow(p.scale_per_frame, kd);
  const double th = p.rotation_rad_per_frame * kd;
  const double cx = (p.width_px - 1) * 0.5;
  const double cy = (p.height_px - 1) * 0.5;
  const double a = s * std::cos(th);
  const double b = s * std::sin(th);
  // x' = c + [a -b; b a](x - c) + k v
  return {a, -b, cx - a * cx + b * cy + kd * p.vx_px_per_frame,
          b, a,  cy - b * cx - a * cy + kd * p.vy_px_per_frame};
}

MovingTexture::MovingTexture(const MovingTextureParams& params) : params_(params) {
  CV_Assert(params.width_px > 0 && params.height_px > 0);
  const int size = texture_size_for(params.width_px, params.height_px);
  texture_ = make_pink_noise_texture(size, params.colour ? 3 : 1, params.seed, 1.1);
}

void MovingTexture::render(int64_t k, cv::Mat& out) const {
  // Frame 0 shows the texture's top-left corner; frame k shows it moved by A_k. warpAffine
  // with WARP_INVERSE_MAP samples texture(A_k^-1 x); BORDER_WRAP makes the plane infinite.
  const cv::Matx23d A = moving_texture_motion(params_, k);
  cv::Matx33d A3(A(0, 0), A(0, 1), A(0, 2), A(1, 0), A(1, 1), A(1, 2), 0, 0, 1);
  const cv::Matx33d inv = A3.inv();
  const cv::Matx23d M(inv(0, 0), inv(0, 1), inv(0, 2), inv(1, 0), inv(1, 1), inv(1, 2));
  cv::warpAffine(texture_, out, M, cv::Size(params_.width_px, params_.height_px),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_WRAP);
  if (params_.noise_stddev > 0.0) {
    cv::RNG rng(params_.seed * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(k));
    cv::Mat noise(out.size(), CV_16SC(out.channels()));
    rng.fill(noise, cv::RNG::NORMAL, 0.0, params_.noise_stddev);
    cv::Mat sum;
    out.convertTo(sum, CV_16S);
    sum += noise;
    sum.convertTo(out, CV_8U);
  }
}

}  // namespace argus::camera
