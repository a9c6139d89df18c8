#pragma once
// The synthetic world as the quadrotor's collision world: the one place where common/world
// meets the dynamics core. Static boxes (buildings, walls, pillars, parked cars) and the
// movers (people, the obstacle course's crossing object) at the time of the query: flying
// into a walker or the moving object is a collision like flying into a facade.

#include <memory>

#include "common/world/world.hpp"
#include "services/vehicle_dynamics/core/collision_world.hpp"

namespace argus::dynamics {

[[nodiscard]] std::shared_ptr<const CollisionWorld> collision_world_of(const world::World& w);

}  // namespace argus::dynamics
