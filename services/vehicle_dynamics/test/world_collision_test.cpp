// The synthetic world as the quadrotor's collision world: buildings and the movers at the
// time of the query.
#include "services/vehicle_dynamics/world_collision.hpp"

#include <gtest/gtest.h>

#include "world.pb.h"

namespace argus::dynamics {
namespace {

TEST(WorldCollision, TheCourseObjectIsAnObstacleWhereItIsAtThatTime) {
  config::WorldConfig cfg;
  cfg.set_scene(config::WorldConfig::OBSTACLE_COURSE);
  const world::World w(cfg);
  const auto collision = collision_world_of(w);
  ASSERT_FALSE(w.scene().movers.empty());
  const world::Mover& m = w.scene().movers.front();
  const world::MoverState at0 = world::mover_state(m, 0.0);
  const Eigen::Vector3d centre0 = at0.position_m + Eigen::Vector3d(0, 0, at0.size_m.z() / 2);
  const auto hit = collision->obstacle_at(centre0, 0.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->id, static_cast<int>(m.id));
  // Some seconds later it has moved on (it crosses the corridor at its speed): that point is
  // free then, and where it went is not.
  const double later = 2.0 * (at0.size_m.y() + at0.size_m.x()) / std::max(0.1, at0.velocity_mps.norm());
  const world::MoverState atT = world::mover_state(m, later);
  ASSERT_GT((atT.position_m - at0.position_m).norm(), at0.size_m.maxCoeff()) << "the object does not move";
  EXPECT_FALSE(collision->obstacle_at(centre0, later).has_value());
  EXPECT_TRUE(collision->obstacle_at(atT.position_m + Eigen::Vector3d(0, 0, atT.size_m.z() / 2), later).has_value());
}

TEST(WorldCollision, BuildingsAndGroundOfTheCity) {
  const world::World w(config::WorldConfig{});
  const auto collision = collision_world_of(w);
  EXPECT_FALSE(collision->occupied({20, 0, 10}, 0.0));  // street 0, flight altitude
  EXPECT_TRUE(collision->occupied({20, 0, -0.1}, 0.0));  // below the ground
  EXPECT_TRUE(collision->occupied({20, 20, 5}, 0.0));   // inside the first block's buildings
}

}  // namespace
}  // namespace argus::dynamics
