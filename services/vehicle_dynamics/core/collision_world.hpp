#pragma once
// The collision query the quadrotor simulation needs from the synthetic world.
//
// The synthetic world library (ground, buildings, targets) is written elsewhere; it only
// has to implement this small interface (or be wrapped by an adapter that does) to be
// used by QuadrotorSim. Contract:
//  - World frame: x, y horizontal, z up, metres (the quadrotor model's frame).
//  - ground_height_m(x, y): the terrain elevation under (x, y). The vehicle rests on it;
//    touching it too fast is a crash ("ground").
//  - obstacle_at(p, t): the solid that contains p at simulation time t [s] (buildings,
//    facades, poles, and objects that move), ground excluded; std::nullopt in free space.
//    Points on a surface count as inside.
//  - Both must be deterministic and side-effect free (they are called several times per
//    step, from one thread).
//
// BoxWorld is the trivial implementation for tests and simple scenes: a flat ground plane
// plus axis-aligned boxes.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace argus::dynamics {

/// What a query hit.
struct ObstacleHit {
  int id = -1;       ///< world-defined id (index of the box in BoxWorld)
  std::string name;  ///< human-readable, carried into the collision event
};

class CollisionWorld {
 public:
  virtual ~CollisionWorld() = default;
  /// Terrain elevation z [m] under the horizontal position (x, y) [m].
  [[nodiscard]] virtual double ground_height_m(double x_m, double y_m) const = 0;
  /// The obstacle containing p_world [m] at time t_s [s], ground excluded.
  [[nodiscard]] virtual std::optional<ObstacleHit> obstacle_at(const Eigen::Vector3d& p_world,
                                                               double t_s = 0.0) const = 0;
  /// Convenience: true if p_world is inside an obstacle or below the ground.
  [[nodiscard]] bool occupied(const Eigen::Vector3d& p_world, double t_s = 0.0) const {
    return p_world.z() < ground_height_m(p_world.x(), p_world.y()) ||
           obstacle_at(p_world, t_s).has_value();
  }
};

struct Box {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();  ///< lower corner (world)
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();  ///< upper corner (world)
  std::string name;
};

/// Flat ground at a constant height plus axis-aligned boxes.
class BoxWorld final : public CollisionWorld {
 public:
  /// Throws argus::Error (usage) for a non-finite ground height or a box whose corners are
  /// not finite or not ordered (min ≤ max per axis).
  explicit BoxWorld(double ground_height_m = 0.0, std::vector<Box> boxes = {});

  [[nodiscard]] double ground_height_m(double x_m, double y_m) const override;
  /// First box (lowest index) containing p (static boxes: any time).
  [[nodiscard]] std::optional<ObstacleHit> obstacle_at(const Eigen::Vector3d& p_world,
                                                       double t_s = 0.0) const override;

  [[nodiscard]] const std::vector<Box>& boxes() const { return boxes_; }

 private:
  double ground_m_;
  std::vector<Box> boxes_;
};

}  // namespace argus::dynamics
