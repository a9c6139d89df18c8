// Scene building from WorldConfig, paths of people and movers, and the world queries.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "common/config/loader.hpp"
#include "common/core/error.hpp"
#include "common/world/world.hpp"
#include "world.pb.h"

namespace argus::world {
namespace {

config::WorldConfig scene_config(config::WorldConfig::Scene scene, uint64_t seed = 1) {
  config::WorldConfig c;
  c.set_scene(scene);
  c.set_seed(seed);
  return c;
}

int count_kind(const Scene& s, Kind kind) {
  int n = 0;
  for (const auto& b : s.boxes) n += b.kind == kind;
  return n;
}

TEST(CityScene, DefaultConfigHasBuildingsStreetsAndParkingLots) {
  // GIVEN an empty config WHEN the scene is built
  const Scene s = build_scene(config::WorldConfig{});
  // THEN 5x5 blocks, 2 of them parking lots, 4 buildings in each of the other 23
  EXPECT_EQ(count_kind(s, Kind::kBuilding), 23 * 4);
  EXPECT_EQ(count_kind(s, Kind::kCar), 2 * 6);
  int roads = 0, parking = 0;
  for (const auto& g : s.ground) {
    roads += g.material == Material::kRoad;
    parking += g.material == Material::kParking;
  }
  EXPECT_EQ(parking, 2);
  EXPECT_EQ(roads, 2 * 6 * 5);  // 6 streets per axis, 5 segments each
  for (const auto& b : s.boxes) {
    if (b.kind != Kind::kBuilding) continue;
    EXPECT_GE(b.max_m.z(), 14.0);
    EXPECT_LE(b.max_m.z(), 40.0);
  }
}

TEST(CityScene, StreetsHaveTheConfiguredWidths) {
  // Default widths cycle 8, 8, 20: street 0 spans x in [-4, 4], block 0 [4, 44], street 1
  // [44, 52], block 1 [52, 92], street 2 [92, 112].
  const World w{config::WorldConfig{}};
  auto facade_to_facade = [&](double x_street_centre) {
    // Cast both ways along x from the street centre, 5 m above ground, in the middle of a
    // block along y (y = 4 + 20 is inside block 0 along y).
    RayHit east, west;
    EXPECT_EQ(w.ray_cast({x_street_centre, 24.0, 5.0}, {1, 0, 0}, 500, 0.0, east), Status::kOk);
    EXPECT_EQ(w.ray_cast({x_street_centre, 24.0, 5.0}, {-1, 0, 0}, 500, 0.0, west), Status::kOk);
    return (east.hit && west.hit) ? east.distance_m + west.distance_m : -1.0;
  };
  // Block (0,0) or its neighbours could be parking lots for another seed; seed 1 keeps
  // buildings on both sides of streets 1 and 2 at y = 24.
  EXPECT_NEAR(facade_to_facade(48.0), 8.0, 1e-9);
  EXPECT_NEAR(facade_to_facade(102.0), 20.0, 1e-9);
}

TEST(WorldQueries, OccupiedInsideBuildingFreeInStreet) {
  const World w{config::WorldConfig{}};
  const Box* building = nullptr;
  for (const auto& b : w.scene().boxes) {
    if (b.kind == Kind::kBuilding) {
      building = &b;
      break;
    }
  }
  ASSERT_NE(building, nullptr);
  const Eigen::Vector3d centre = 0.5 * (building->min_m + building->max_m);
  EXPECT_TRUE(w.occupied(centre, 0.0));
  EXPECT_FALSE(w.occupied({centre.x(), centre.y(), building->max_m.z() + 0.5}, 0.0));
  EXPECT_FALSE(w.occupied({0.0, 24.0, 10.0}, 0.0));   // street 0, 10 m up
  EXPECT_FALSE(w.occupied({0.0, 0.0, 0.01}, 0.0));    // junction at the origin
  EXPECT_TRUE(w.occupied({0.0, 0.0, -0.01}, 0.0));    // below the ground
  EXPECT_TRUE(w.occupied({NAN, 0.0, 5.0}, 0.0));      // documented: NaN is occupied
  EXPECT_DOUBLE_EQ(World::ground_height(12.0, -3.0), 0.0);
}

TEST(WorldQueries, RayCastHitsFacadeAtTheRightDistance) {
  // GIVEN a box whose -x face is at x = 7
  Scene s;
  Box b;
  b.min_m = {7, -5, 0};
  b.max_m = {9, 5, 10};
  b.id = 42;
  b.kind = Kind::kBuilding;
  s.boxes.push_back(b);
  const World w(s);
  // WHEN a ray leaves (1, 0.5, 3) at 30 degrees to +x, in the horizontal plane
  const double a = 30.0 * M_PI / 180.0;
  RayHit hit;
  ASSERT_EQ(w.ray_cast({1, 0.5, 3}, {std::cos(a), std::sin(a), 0}, 100, 0.0, hit), Status::kOk);
  // THEN it hits the facade at 6 / cos(30 deg)
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance_m, 6.0 / std::cos(a), 1e-9);
  EXPECT_EQ(hit.id, 42U);
  EXPECT_EQ(hit.kind, Kind::kBuilding);
  EXPECT_NEAR(hit.normal.x(), -1.0, 1e-12);
  EXPECT_NEAR(hit.point_m.x(), 7.0, 1e-9);
  // Looking down instead: the ground at 3 / sin(45 deg).
  ASSERT_EQ(w.ray_cast({1, 0.5, 3}, {-1, 0, -1}, 100, 0.0, hit), Status::kOk);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.kind, Kind::kGround);
  EXPECT_NEAR(hit.distance_m, 3.0 * std::sqrt(2.0), 1e-9);
  // Out of range: no hit. Bad input: a status, no hit.
  ASSERT_EQ(w.ray_cast({1, 0.5, 3}, {1, 0, 0}, 5.9, 0.0, hit), Status::kOk);
  EXPECT_FALSE(hit.hit);
  EXPECT_EQ(w.ray_cast({1, 0.5, 3}, {0, 0, 0}, 10, 0.0, hit), Status::kInvalidArgument);
  EXPECT_EQ(w.ray_cast({1, NAN, 3}, {1, 0, 0}, 10, 0.0, hit), Status::kNonFinite);
  EXPECT_EQ(w.ray_cast({1, 0, 3}, {1, 0, 0}, 10, INFINITY, hit), Status::kNonFinite);
  EXPECT_FALSE(hit.hit);
}

TEST(PlazaScene, PeopleHaveUniqueIdsAndStayInsideTheMargin) {
  const World w{scene_config(config::WorldConfig::PLAZA)};
  std::vector<MoverState> people;
  std::set<uint32_t> ids;
  for (double t = 0.0; t < 300.0; t += 0.5) {
    ASSERT_EQ(w.people_at(t, people), Status::kOk);
    ASSERT_EQ(people.size(), 6U);
    for (const auto& p : people) {
      ids.insert(p.id);
      EXPECT_LE(std::abs(p.position_m.x()), 20.0 - 3.0 + 1e-9);
      EXPECT_LE(std::abs(p.position_m.y()), 15.0 - 3.0 + 1e-9);
      EXPECT_DOUBLE_EQ(p.size_m.z(), 1.7);
      // A person is an obstacle at its position, at that time.
      EXPECT_TRUE(w.occupied(p.position_m + Eigen::Vector3d(0, 0, 1.0), t));
    }
  }
  EXPECT_EQ(ids, (std::set<uint32_t>{1, 2, 3, 4, 5, 6}));
}

TEST(PlazaScene, PillarsStandWhereConfiguredAndChangeNothingElse) {
  config::WorldConfig cfg = scene_config(config::WorldConfig::PLAZA);
  const World plain{cfg};
  auto* pillar = cfg.mutable_plaza()->add_pillar();
  pillar->set_x_m(-0.3);
  pillar->set_y_m(-8.3);
  const World with{cfg};
  // A ray along x at 1 m height meets the pillar's face at x = -0.36.
  RayHit hit;
  ASSERT_EQ(with.ray_cast({-3, -8.3, 1}, {1, 0, 0}, 10, 0.0, hit), Status::kOk);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.kind, Kind::kObstacle);
  EXPECT_NEAR(hit.point_m.x(), -0.36, 1e-9);
  EXPECT_FALSE(with.occupied({-0.3, -8.3, 2.6}, 0.0));  // 2.5 m tall
  // Everything else is the plain plaza's: the same boxes first, the same people.
  ASSERT_EQ(with.scene().boxes.size(), plain.scene().boxes.size() + 1);
  for (size_t i = 0; i < plain.scene().boxes.size(); ++i) {
    EXPECT_EQ(with.scene().boxes[i].min_m, plain.scene().boxes[i].min_m) << i;
    EXPECT_EQ(with.scene().boxes[i].texture_offset_m, plain.scene().boxes[i].texture_offset_m) << i;
  }
  std::vector<MoverState> a, b;
  ASSERT_EQ(plain.people_at(12.5, a), Status::kOk);
  ASSERT_EQ(with.people_at(12.5, b), Status::kOk);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].position_m, b[i].position_m);
  // Outside the plaza: refused.
  pillar->set_x_m(30);
  EXPECT_THROW(World{cfg}, Error);
}

TEST(PlazaScene, PathsAreDeterministicAndContinuous) {
  const World a{scene_config(config::WorldConfig::PLAZA, 7)};
  const World b{scene_config(config::WorldConfig::PLAZA, 7)};
  const World c{scene_config(config::WorldConfig::PLAZA, 8)};
  std::vector<MoverState> pa, pb, pc, prev;
  const double dt = 0.01;
  double max_step_over_speed_dt = 0.0;
  bool any_difference_to_other_seed = false;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * dt;
    ASSERT_EQ(a.people_at(t, pa), Status::kOk);
    ASSERT_EQ(b.people_at(t, pb), Status::kOk);
    ASSERT_EQ(c.people_at(t, pc), Status::kOk);
    for (size_t i = 0; i < pa.size(); ++i) {
      ASSERT_EQ(pa[i].position_m, pb[i].position_m);  // same seed: bit-identical
      any_difference_to_other_seed |= pa[i].position_m != pc[i].position_m;
      const double speed = pa[i].velocity_mps.norm();
      EXPECT_GT(speed, 0.8 - 1e-9);
      EXPECT_LT(speed, 1.6 + 1e-9);
      if (!prev.empty()) {
        const double step = (pa[i].position_m - prev[i].position_m).norm();
        max_step_over_speed_dt = std::max(max_step_over_speed_dt, step / (speed * dt));
      }
    }
    prev = pa;
  }
  EXPECT_TRUE(any_difference_to_other_seed);
  // Continuous: never more than the walked distance per step (corners cut it short).
  EXPECT_LE(max_step_over_speed_dt, 1.0 + 1e-6);
  EXPECT_GT(max_step_over_speed_dt, 0.99);
}

TEST(PlazaScene, ScriptedPersonFollowsWaypoints) {
  auto cfg = scene_config(config::WorldConfig::PLAZA);
  cfg.mutable_plaza()->set_random_people(0);
  auto* p = cfg.mutable_plaza()->add_person();
  p->set_id(17);
  p->set_speed_mps(2.0);
  p->set_loop(false);
  auto* w0 = p->add_waypoint();
  w0->set_x_m(-5);
  w0->set_y_m(0);
  auto* w1 = p->add_waypoint();
  w1->set_x_m(5);
  w1->set_y_m(0);
  const World w(cfg);
  std::vector<MoverState> people;
  ASSERT_EQ(w.people_at(2.5, people), Status::kOk);
  ASSERT_EQ(people.size(), 1U);
  EXPECT_EQ(people[0].id, 17U);
  EXPECT_NEAR(people[0].position_m.x(), 0.0, 1e-12);  // 5 m walked from x = -5
  ASSERT_EQ(w.people_at(7.5, people), Status::kOk);   // 15 m: back from x = 5 by 5 m
  EXPECT_NEAR(people[0].position_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(people[0].velocity_mps.x(), -2.0, 1e-12);
  EXPECT_EQ(w.people_at(NAN, people), Status::kNonFinite);
  EXPECT_TRUE(people.empty());
}

TEST(ObstacleCourse, HasWallsCeilingFrontalObstacleAndCrossingMover) {
  const World w{scene_config(config::WorldConfig::OBSTACLE_COURSE)};
  // Ceiling at 3 m over x in [18, 26]: free below, occupied inside the slab.
  EXPECT_FALSE(w.occupied({22, 0, 2.5}, 0.0));
  EXPECT_TRUE(w.occupied({22, 0, 3.1}, 0.0));
  // Frontal obstacle at x in [45, 46] over y in [-5, 1]; gap at y in (1, 5).
  EXPECT_TRUE(w.occupied({45.5, -2, 1}, 0.0));
  EXPECT_FALSE(w.occupied({45.5, 3, 1}, 0.0));
  // Walls at |y| in [5, 5.5].
  EXPECT_TRUE(w.occupied({10, 5.2, 1}, 0.0));
  RayHit hit;
  // The mover crosses along y at x = 32, 0.8 m/s, from y = -4.5 to 4.5 and back (22.5 s).
  std::vector<MoverState> m;
  ASSERT_EQ(w.movers_at(0.0, m), Status::kOk);
  ASSERT_EQ(m.size(), 1U);
  EXPECT_EQ(m[0].kind, Kind::kMover);
  EXPECT_NEAR(m[0].position_m.y(), -4.5, 1e-12);
  ASSERT_EQ(w.movers_at(9.0 / 0.8, m), Status::kOk);
  EXPECT_NEAR(m[0].position_m.y(), 4.5, 1e-9);
  ASSERT_EQ(w.movers_at(9.0 / 0.8 + 1.0, m), Status::kOk);
  EXPECT_NEAR(m[0].position_m.y(), 3.7, 1e-9);
  EXPECT_LT(m[0].velocity_mps.y(), 0.0);
  // A ray along the corridor at the mover's height hits it when it is in the middle.
  const double t_mid = 4.5 / 0.8;
  ASSERT_EQ(w.ray_cast({29, 0, 1}, {1, 0, 0}, 100, t_mid, hit), Status::kOk);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.kind, Kind::kMover);
  EXPECT_NEAR(hit.distance_m, 32.0 - 0.5 - 29.0, 1e-9);
  int pillars = 0;
  for (const auto& b : w.scene().boxes) {
    pillars += b.kind == Kind::kObstacle && b.max_m.x() - b.min_m.x() < 0.81;
  }
  EXPECT_EQ(pillars, 4);
}

TEST(WorldConfigChecks, InconsistentConfigIsAUsageError) {
  auto expect_usage = [](const config::WorldConfig& c) {
    try {
      (void)build_scene(c);
      ADD_FAILURE() << "no error for " << c.ShortDebugString();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kUsage) << e.what();
    }
  };
  config::WorldConfig c;
  c.mutable_city()->set_min_height_m(50);
  expect_usage(c);
  c = {};
  c.mutable_city()->set_parking_lots(26);
  expect_usage(c);
  c = scene_config(config::WorldConfig::PLAZA);
  c.mutable_plaza()->add_person()->set_id(3);  // no waypoint
  expect_usage(c);
  c = scene_config(config::WorldConfig::PLAZA);
  auto* p = c.mutable_plaza()->add_person();
  p->set_id(2);  // taken by a random person
  p->add_waypoint();
  expect_usage(c);
  c = scene_config(config::WorldConfig::OBSTACLE_COURSE);
  c.mutable_obstacle_course()->set_frontal_obstacle_x_m(100);
  expect_usage(c);
}

TEST(WorldConfigChecks, LoaderReadsTextFormatAndAppliesTheRanges) {
  // The schema's (min)/(max) options are checked by the one config loader.
  config::WorldConfig c;
  config::parse_text(
      "scene: PLAZA\n"
      "plaza { random_people: 2 person { id: 9 waypoint { x_m: 1 y_m: 2 } } }\n"
      "city { street_widths_m: 10 street_widths_m: 25 }\n",
      "test.pbtxt", &c);
  const World w(c);
  std::vector<MoverState> people;
  ASSERT_EQ(w.people_at(1.0, people), Status::kOk);
  EXPECT_EQ(people.size(), 3U);
  config::WorldConfig d;
  config::LoadedConfig loaded;
  EXPECT_THROW(config::load("", {"city.blocks_x=65"}, &d, &loaded), Error);
  EXPECT_THROW(config::load("", {"render.noise_stddev=-1"}, &d, &loaded), Error);
  config::load("", {"city.block_size_m=60"}, &d, &loaded);
  EXPECT_DOUBLE_EQ(d.city().block_size_m(), 60.0);
}

TEST(Paths, SingleWaypointOrZeroSpeedStays) {
  MoverPath p;
  p.waypoints_m = {{3, 4}};
  Eigen::Vector2d v;
  EXPECT_EQ(evaluate_path(p, 12.0, &v), Eigen::Vector2d(3, 4));
  EXPECT_EQ(v, Eigen::Vector2d::Zero());
  p.waypoints_m = {{0, 0}, {10, 0}};
  p.speed_mps = 0.0;
  EXPECT_EQ(evaluate_path(p, 12.0, &v), Eigen::Vector2d(0, 0));
  // Negative times wrap like positive ones (closed loop of 20 m at 1 m/s).
  p.speed_mps = 1.0;
  EXPECT_NEAR((evaluate_path(p, -1.0) - Eigen::Vector2d(1, 0)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace argus::world
