#include "common/world/thin_lens.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"

namespace argus::world {
namespace {

static_assert(kMaxBlurPx == 32.0, "the last blur level is a 32 px circle");

/// σ of the blur levels [px]: 0 = the sharp frame; 8 px = a 32 px circle (kMaxBlurPx). A pixel between two
/// levels takes the mixture of both whose second moment is its own σ²: weight
/// (σ² − σ_k²) / (σ_{k+1}² − σ_k²) on the upper one.
constexpr std::array<double, 7> kLevelSigma{0.0, 0.5, 1.0, 2.0, 3.0, 4.5, 8.0};
/// The per-pixel σ is quantised to 1/kSigmaSteps px to look its levels and weights up.
constexpr int kSigmaSteps = 64;
/// Levels of this σ and more are blurred at half resolution.
constexpr double kHalfResolutionSigma = 2.0;

/// out[e] = (lo[e] · (256 − w[e]) + hi[e] · w[e] + 128) / 256 over n bytes. `out` may be `lo`
/// or `hi` (each byte reads only its own index before it is written).
void blend_run(const uint8_t* lo, const uint8_t* hi, const uint16_t* w, uint8_t* out, int n) {
  for (int e = 0; e < n; ++e) {
    const unsigned we = w[e];
    out[e] = static_cast<uint8_t>((lo[e] * (256U - we) + hi[e] * we + 128U) >> 8U);
  }
}

/// A v(s) of eq. (1) [mm²], or NaN for an invalid lens.
double aperture_times_image_distance_mm2(const ThinLens& lens) {
  if (check(lens) != Status::kOk) return std::numeric_limits<double>::quiet_NaN();
  const double A = lens.focal_length_mm / lens.f_number;
  const double v = lens.focal_length_mm / (1.0 - lens.focal_length_mm * 1e-3 * lens.focus_dioptre);
  return A * v;
}

}  // namespace

Status check(const ThinLens& lens) {
  if (!std::isfinite(lens.focal_length_mm) || !std::isfinite(lens.f_number) ||
      !std::isfinite(lens.focus_dioptre) || !std::isfinite(lens.pixel_pitch_mm)) {
    return Status::kNonFinite;
  }
  if (!(lens.focal_length_mm > 0.0) || !(lens.f_number > 0.0) || !(lens.pixel_pitch_mm > 0.0) ||
      lens.focus_dioptre < 0.0 || lens.focal_length_mm * 1e-3 * lens.focus_dioptre >= 1.0) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

double blur_circle_px(const ThinLens& lens, double depth_m) {
  const double Av = aperture_times_image_distance_mm2(lens);
  if (!std::isfinite(Av) || !(depth_m > 0.0)) return 0.0;
  const double dioptre = std::isinf(depth_m) ? 0.0 : 1.0 / depth_m;
  return Av * std::fabs(lens.focus_dioptre - dioptre) * 1e-3 / lens.pixel_pitch_mm;  // eq. (1)
}

DepthOfField depth_of_field(const ThinLens& lens, double acceptable_circle_px) {
  const double Av = aperture_times_image_distance_mm2(lens);
  if (!std::isfinite(Av) || !(acceptable_circle_px > 0.0)) return {};
  // |1/s − 1/z| <= c0 / (A v) [1/m]
  const double band = acceptable_circle_px * lens.pixel_pitch_mm / (Av * 1e-3);
  const double near_dpt = lens.focus_dioptre + band, far_dpt = lens.focus_dioptre - band;
  DepthOfField d;
  d.near_m = 1.0 / near_dpt;
  d.far_m = far_dpt > 0.0 ? 1.0 / far_dpt : std::numeric_limits<double>::infinity();
  return d;
}

bool in_depth_of_field(const ThinLens& lens, double acceptable_circle_px, double depth_m) {
  if (!(depth_m > 0.0)) return false;
  const DepthOfField d = depth_of_field(lens, acceptable_circle_px);
  return d.near_m > 0.0 && depth_m >= d.near_m && depth_m <= d.far_m;
}

double exposure_gain(double reference_f_number, double f_number, double brightness) {
  if (!(reference_f_number > 0.0) || !(f_number > 0.0) || !std::isfinite(f_number)) return 1.0;
  const double r = reference_f_number / f_number;
  return brightness * r * r;
}

void validate(const DefocusParams& params) {
  if (!(params.max_blur_px > 0.0) || !(params.max_blur_px <= kMaxBlurPx)) {
    throw usage_error("DefocusParams.max_blur_px: must be in (0, " + std::to_string(static_cast<int>(kMaxBlurPx)) +
                      "] px");
  }
}

Defocus::Defocus(const DefocusParams& params) : params_(params) { validate(params); }

Status Defocus::apply(const cv::Mat& sharp, const cv::Mat& depth_m, const ThinLens& lens, cv::Mat& out) {
  last_max_blur_px_ = 0.0;
  if (sharp.empty() || sharp.type() != CV_8UC3 || depth_m.type() != CV_32FC1 || depth_m.size() != sharp.size()) {
    return Status::kBadImageSize;
  }
  const Status s = check(lens);
  if (s != Status::kOk) return s;

  // σ per pixel from its depth, eq. (1), σ = c / 4, clipped, quantised to 1/kSigmaSteps px.
  const double Av = aperture_times_image_distance_mm2(lens);
  const double sigma_per_dpt = Av * 1e-3 / lens.pixel_pitch_mm / 4.0;
  const int q_max = static_cast<int>(std::floor(params_.max_blur_px / 4.0 * kSigmaSteps));
  const auto q_scale = static_cast<float>(sigma_per_dpt * kSigmaSteps);
  const auto focus = static_cast<float>(lens.focus_dioptre);
  const auto q_cap = static_cast<float>(q_max);
  sigma_q_.create(sharp.size(), CV_16UC1);
  // (The sizes in locals: the stores below could alias a cv::Mat's fields otherwise, and the
  // loops would neither be vectorised nor keep them in registers.)
  const int W = sharp.cols, H = sharp.rows;
  uint16_t q_low = UINT16_MAX, q_top = 0;
  for (int j = 0; j < H; ++j) {
    const float* z = depth_m.ptr<float>(j);
    uint16_t* q = sigma_q_.ptr<uint16_t>(j);
    uint16_t lo = UINT16_MAX, hi = 0;
    for (int i = 0; i < W; ++i) {  // a loop the compiler vectorises
      const float d = z[i];
      // NaN and non-positive depths: in focus. 1 / +inf = 0 dpt (sky).
      const float inverse = 1.0F / d;  // unconditional, so that the select below vectorises
      const float defocus_dpt = d > 0.0F ? std::fabs(focus - inverse) : 0.0F;
      const float v = defocus_dpt * q_scale + 0.5F;
      q[i] = static_cast<uint16_t>(static_cast<int>(v < q_cap ? v : q_cap));
      lo = std::min(lo, q[i]);
      hi = std::max(hi, q[i]);
    }
    q_low = std::min(q_low, lo);
    q_top = std::max(q_top, hi);
  }
  last_max_blur_px_ = 4.0 * q_top / kSigmaSteps;
  // Nothing blurs by more than a 16th of a pixel: the pinhole image is the lens' image.
  if (q_top * 4 <= kSigmaSteps / 16) {
    sharp.copyTo(out);
    return Status::kOk;
  }

  // Per quantised σ: the two levels around it and the 8-bit weight of the upper one; and the
  // levels between those of the smallest and the largest σ (some pixel may use each).
  lut_.resize(static_cast<std::size_t>(q_top) + 1);
  for (int qi = 0; qi <= q_top; ++qi) {
    const double sg = static_cast<double>(qi) / kSigmaSteps;
    std::size_t k = 0;
    while (k + 2 < kLevelSigma.size() && kLevelSigma[k + 1] <= sg) ++k;
    const double lo2 = kLevelSigma[k] * kLevelSigma[k], hi2 = kLevelSigma[k + 1] * kLevelSigma[k + 1];
    const double w = std::clamp((sg * sg - lo2) / (hi2 - lo2), 0.0, 1.0);
    Blend& b = lut_[static_cast<std::size_t>(qi)];
    b.lower = static_cast<uint8_t>(k);
    b.weight = static_cast<uint16_t>(std::lround(256.0 * w));
    if (b.weight == 256) {
      ++b.lower;
      b.weight = 0;
    }
    b.upper = static_cast<uint8_t>(b.weight != 0 ? b.lower + 1 : b.lower);
  }
  std::array<bool, kLevelSigma.size()> used{};
  const Blend& b_low = lut_[q_low];
  const Blend& b_top = lut_[q_top];
  for (std::size_t k = b_low.lower; k <= b_top.lower + (b_top.weight != 0 ? 1U : 0U); ++k) used[k] = true;
  // The levels, each blurred from the one below it (Gaussians compose: σ² add), so that each
  // takes a small kernel: at full resolution for the small σ; the large ones at half resolution
  // (pyrDown and pyrUp, whose 5-tap kernels sample the same grid and add a σ² of 1 px² each;
  // σ_half = sqrt(σ² − 2) / 2): a quarter of the work, and a large blur has nothing a
  // half-resolution image lacks.
  levels_.resize(kLevelSigma.size());
  const auto blur = [](const cv::Mat& in, cv::Mat& result, double sg) {
    const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sg)));
    cv::GaussianBlur(in, result, cv::Size(2 * r + 1, 2 * r + 1), sg, sg, cv::BORDER_REFLECT_101);
  };
  const cv::Mat* below = &sharp;
  double below_sigma = 0.0;
  double half_sigma = -1.0;  // σ of half_ [half-resolution px]; < 0: not made yet
  for (std::size_t k = 1; k < kLevelSigma.size(); ++k) {
    if (!used[k]) continue;
    const double sg = kLevelSigma[k];
    if (sg < kHalfResolutionSigma) {
      blur(*below, levels_[k], std::sqrt(sg * sg - below_sigma * below_sigma));
      below = &levels_[k];
      below_sigma = sg;
      continue;
    }
    const double sh = std::sqrt(sg * sg - 2.0) / 2.0;
    if (half_sigma < 0.0) {
      cv::pyrDown(sharp, half_, cv::Size((sharp.cols + 1) / 2, (sharp.rows + 1) / 2), cv::BORDER_REFLECT_101);
      half_sigma = 0.0;
    }
    blur(half_, half_blurred_, std::sqrt(sh * sh - half_sigma * half_sigma));
    cv::swap(half_, half_blurred_);
    half_sigma = sh;
    cv::pyrUp(half_, levels_[k], sharp.size(), cv::BORDER_REFLECT_101);
  }
  // Each pixel blends the two levels around its σ. Per row: one lookup per pixel spreads its
  // weight over its three channels, and each run of pixels between the same two levels (depth
  // is smooth: runs are long) is blended by one loop over its bytes, which the compiler
  // vectorises. A weight of 0 blends a level with itself.
  out.create(sharp.size(), CV_8UC3);
  weights_.resize(3 * static_cast<std::size_t>(W));
  std::array<const uint8_t*, kLevelSigma.size()> row{};
  const Blend* lut = lut_.data();
  uint16_t* w3 = weights_.data();
  for (int j = 0; j < H; ++j) {
    for (std::size_t k = 0; k < kLevelSigma.size(); ++k) {
      row[k] = k == 0 ? sharp.ptr<uint8_t>(j) : used[k] ? levels_[k].ptr<uint8_t>(j) : nullptr;
    }
    const uint16_t* q = sigma_q_.ptr<uint16_t>(j);
    uint8_t* o = out.ptr<uint8_t>(j);
    int i = 0;
    while (i < W) {
      const Blend first = lut[q[i]];
      int end = i;
      for (; end < W; ++end) {
        const Blend b = lut[q[end]];
        if (b.lower != first.lower || b.upper != first.upper) break;
        w3[3 * end] = w3[3 * end + 1] = w3[3 * end + 2] = b.weight;
      }
      blend_run(row[first.lower] + 3 * i, row[first.upper] + 3 * i, w3 + 3 * i, o + 3 * i, 3 * (end - i));
      i = end;
    }
  }
  return Status::kOk;
}

}  // namespace argus::world
