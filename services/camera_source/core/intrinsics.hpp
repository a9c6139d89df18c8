#pragma once
// Pinhole intrinsics of the published image size.

#include <array>

namespace argus::camera {

struct Intrinsics {
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  std::array<double, 5> distortion{};  ///< k1, k2, p1, p2, k3
};

struct IntrinsicsParams {
  double hfov_rad = 1.0471975511965976;  ///< used when fx_px is 0
  double fx_px = 0, fy_px = 0;           ///< 0 = from hfov (fy = fx: square pixels)
  double cx_px = -1, cy_px = -1;         ///< < 0 = image centre (w-1)/2, (h-1)/2
  std::array<double, 5> distortion{};
};

/// fx = (w/2) / tan(hfov/2) when not given.
[[nodiscard]] Intrinsics make_intrinsics(const IntrinsicsParams& p, int width_px, int height_px);

}  // namespace argus::camera
