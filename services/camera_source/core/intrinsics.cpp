#include "services/camera_source/core/intrinsics.hpp"

#include <cmath>

namespace argus::camera {

Intrinsics make_intrinsics(const IntrinsicsParams& p, int width_px, int height_px) {
  Intrinsics k;
  k.fx_px = p.fx_px > 0 ? p.fx_px : 0.5 * width_px / std::tan(0.5 * p.hfov_rad);
  k.fy_px = p.fy_px > 0 ? p.fy_px : k.fx_px;
  k.cx_px = p.cx_px >= 0 ? p.cx_px : 0.5 * (width_px - 1);
  k.cy_px = p.cy_px >= 0 ? p.cy_px : 0.5 * (height_px - 1);
  k.distortion = p.distortion;
  return k;
}

}  // namespace argus::camera
