#include "services/vehicle_dynamics/world_collision.hpp"

#include <string>
#include <vector>

namespace argus::dynamics {
namespace {

class SyntheticWorldCollision final : public CollisionWorld {
 public:
  SyntheticWorldCollision(BoxWorld statics, std::vector<world::Mover> movers)
      : statics_(std::move(statics)), movers_(std::move(movers)) {}

  [[nodiscard]] double ground_height_m(double x_m, double y_m) const override {
    return statics_.ground_height_m(x_m, y_m);
  }

  [[nodiscard]] std::optional<ObstacleHit> obstacle_at(const Eigen::Vector3d& p, double t_s) const override {
    if (auto hit = statics_.obstacle_at(p, t_s)) return hit;
    for (const auto& m : movers_) {
      const world::Box b = world::mover_state(m, t_s).box();
      if ((p.array() >= b.min_m.array()).all() && (p.array() <= b.max_m.array()).all()) {
        return ObstacleHit{static_cast<int>(m.id), std::string(world::to_string(m.kind)) + " " + std::to_string(m.id)};
      }
    }
    return std::nullopt;
  }

 private:
  BoxWorld statics_;
  std::vector<world::Mover> movers_;
};

}  // namespace

std::shared_ptr<const CollisionWorld> collision_world_of(const world::World& w) {
  std::vector<Box> boxes;
  boxes.reserve(w.scene().boxes.size());
  for (const auto& b : w.scene().boxes) {
    boxes.push_back({b.min_m, b.max_m, std::string(world::to_string(b.kind)) + " " + std::to_string(b.id)});
  }
  return std::make_shared<SyntheticWorldCollision>(BoxWorld(world::World::ground_height(0, 0), std::move(boxes)),
                                                   w.scene().movers);
}

}  // namespace argus::dynamics
