#include "services/vehicle_dynamics/core/collision_world.hpp"

#include <cmath>
#include <utility>

#include "common/core/error.hpp"

namespace argus::dynamics {

BoxWorld::BoxWorld(double ground_height_m, std::vector<Box> boxes)
    : ground_m_(ground_height_m), boxes_(std::move(boxes)) {
  if (!std::isfinite(ground_m_)) throw usage_error("BoxWorld: ground height must be finite");
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    if (!b.min_m.allFinite() || !b.max_m.allFinite() ||
        (b.min_m.array() > b.max_m.array()).any()) {
      throw usage_error("BoxWorld: box " + std::to_string(i) + " ('" + b.name +
                        "') needs finite corners with min <= max");
    }
  }
}

double BoxWorld::ground_height_m(double /*x_m*/, double /*y_m*/) const { return ground_m_; }

std::optional<ObstacleHit> BoxWorld::obstacle_at(const Eigen::Vector3d& p, double /*t_s*/) const {
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    if ((p.array() >= b.min_m.array()).all() && (p.array() <= b.max_m.array()).all()) {
      return ObstacleHit{static_cast<int>(i), b.name};
    }
  }
  return std::nullopt;
}

}  // namespace argus::dynamics
