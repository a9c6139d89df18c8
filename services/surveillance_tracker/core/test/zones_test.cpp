// Critical areas: polygon test, inertia against flicker, intrusion and exit events.
#include <gtest/gtest.h>

#include <vector>

#include "common/core/error.hpp"
#include "services/surveillance_tracker/core/zones.hpp"

namespace argus::surveillance {
namespace {

const std::vector<Eigen::Vector2d> kSquare{{0, 0}, {4, 0}, {4, 4}, {0, 4}};

ZoneParams square_zone(int inertia) {
  ZoneParams z;
  z.areas.push_back({7, "gate", kSquare});
  z.inertia_frames = inertia;
  return z;
}

Track at(uint64_t id, double x, double y, TrackState state = TrackState::kConfirmed) {
  Track t;
  t.id = id;
  t.state = state;
  t.has_ground = true;
  t.ground_m = {x, y};
  t.ground_velocity_mps = {1.0, 0.0};
  return t;
}

TEST(PointInPolygon, ConvexAndConcave) {
  EXPECT_TRUE(point_in_polygon({2, 2}, kSquare));
  EXPECT_FALSE(point_in_polygon({5, 2}, kSquare));
  EXPECT_FALSE(point_in_polygon({-0.1, 2}, kSquare));
  // An L shape (concave), clockwise.
  const std::vector<Eigen::Vector2d> l{{0, 0}, {0, 4}, {1, 4}, {1, 1}, {4, 1}, {4, 0}};
  EXPECT_TRUE(point_in_polygon({0.5, 3}, l));
  EXPECT_TRUE(point_in_polygon({3, 0.5}, l));
  EXPECT_FALSE(point_in_polygon({3, 3}, l));
  EXPECT_FALSE(point_in_polygon({1, 1}, std::vector<Eigen::Vector2d>{{0, 0}, {1, 1}}));
}

TEST(ZoneMonitor, IntrusionAfterInertiaFramesCarriesTrackAndGround) {
  ZoneMonitor z(square_zone(3));
  std::vector<ZoneEvent> ev;
  z.update(std::vector<Track>{at(1, -1, 2)}, 0, ev);
  z.update(std::vector<Track>{at(1, 0.5, 2)}, 1, ev);
  z.update(std::vector<Track>{at(1, 1.0, 2)}, 2, ev);
  EXPECT_TRUE(ev.empty());
  z.update(std::vector<Track>{at(1, 1.5, 2)}, 3, ev);  // third frame inside
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, ZoneEvent::Kind::kIntrusion);
  EXPECT_EQ(ev[0].area_id, 7u);
  EXPECT_EQ(ev[0].track_id, 1u);
  EXPECT_EQ(ev[0].stamp_ns, 3);
  EXPECT_EQ(ev[0].ground_m, Eigen::Vector2d(1.5, 2));
  EXPECT_EQ(ev[0].ground_velocity_mps, Eigen::Vector2d(1.0, 0));
  EXPECT_TRUE(z.inside(1, 7));
}

TEST(ZoneMonitor, FlickerAcrossTheBoundaryRaisesNothing) {
  ZoneMonitor z(square_zone(2));
  std::vector<ZoneEvent> ev;
  for (int k = 0; k < 20; ++k) z.update(std::vector<Track>{at(1, k % 2 ? 0.1 : -0.1, 2)}, k, ev);
  EXPECT_TRUE(ev.empty());
}

TEST(ZoneMonitor, ExitAfterInertiaFramesOutsideAndOneIntrusionOnly) {
  ZoneMonitor z(square_zone(2));
  std::vector<ZoneEvent> ev;
  int64_t s = 0;
  for (int k = 0; k < 5; ++k) z.update(std::vector<Track>{at(1, 2, 2)}, s++, ev);
  z.update(std::vector<Track>{at(1, 5, 2)}, s++, ev);  // one frame out: flicker
  z.update(std::vector<Track>{at(1, 2, 2)}, s++, ev);
  ASSERT_EQ(ev.size(), 1u);
  z.update(std::vector<Track>{at(1, 5, 2)}, s++, ev);
  z.update(std::vector<Track>{at(1, 6, 2)}, s++, ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].kind, ZoneEvent::Kind::kExit);
  EXPECT_FALSE(ev[1].track_deleted);
  EXPECT_FALSE(z.inside(1, 7));
}

TEST(ZoneMonitor, OnlyConfirmedTracksIntrude) {
  ZoneMonitor z(square_zone(1));
  std::vector<ZoneEvent> ev;
  z.update(std::vector<Track>{at(1, 2, 2, TrackState::kTentative), at(2, 2, 2, TrackState::kLost)}, 0, ev);
  EXPECT_TRUE(ev.empty());
  Track no_ground = at(3, 2, 2);
  no_ground.has_ground = false;
  z.update(std::vector<Track>{no_ground}, 1, ev);
  EXPECT_TRUE(ev.empty());
}

TEST(ZoneMonitor, DeletedTrackInsideRaisesAnExit) {
  ZoneMonitor z(square_zone(1));
  std::vector<ZoneEvent> ev;
  z.update(std::vector<Track>{at(4, 2, 2)}, 0, ev);
  ASSERT_EQ(ev.size(), 1u);
  z.update(std::vector<Track>{}, 1, ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].kind, ZoneEvent::Kind::kExit);
  EXPECT_TRUE(ev[1].track_deleted);
  EXPECT_EQ(ev[1].track_id, 4u);
}

TEST(ZoneMonitor, RejectsBadAreas) {
  ZoneParams z = square_zone(1);
  z.areas[0].polygon_m.resize(2);
  SurveillanceParams p;
  p.zones = z;
  p.ground.image_points_px = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  p.ground.ground_points_m = p.ground.image_points_px;
  EXPECT_THROW(validate(p), Error);
  z = square_zone(0);
  EXPECT_THROW(ZoneMonitor{z}, Error);
}

}  // namespace
}  // namespace argus::surveillance
