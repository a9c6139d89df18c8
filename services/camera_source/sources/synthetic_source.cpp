#include "services/camera_source/sources/synthetic_source.hpp"

#include <sstream>

namespace argus::camera {

std::string SyntheticSource::describe() const {
  const auto& p = scene_.params();
  std::ostringstream out;
  out << "synthetic moving_texture (" << p.width_px << "x" << p.height_px << ", seed " << p.seed
      << ", v = (" << p.vx_px_per_frame << ", " << p.vy_px_per_frame << ") px/frame)";
  return out.str();
}

}  // namespace argus::camera
