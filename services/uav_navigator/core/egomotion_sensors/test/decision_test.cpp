// Pure decision functions of the egomotion_sensors strategy (seed 000 §6): fuzzy classes,
// depth clusters, sensor sectors, the FA/AC/NA vote (Table 3), height control (Table 4),
// view control.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "common/core/error.hpp"
#include "services/uav_navigator/core/egomotion_sensors/clusters.hpp"
#include "services/uav_navigator/core/egomotion_sensors/fuzzy.hpp"
#include "services/uav_navigator/core/egomotion_sensors/height_control.hpp"
#include "services/uav_navigator/core/egomotion_sensors/sensors.hpp"
#include "services/uav_navigator/core/egomotion_sensors/view_control.hpp"
#include "services/uav_navigator/core/egomotion_sensors/vote.hpp"

namespace argus::nav::ego {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr auto kNear = DistanceClass::kNear;
constexpr auto kMedium = DistanceClass::kMedium;
constexpr auto kFar = DistanceClass::kFar;
constexpr auto NA = Preference::kNotAcceptable;
constexpr auto AC = Preference::kAcceptable;
constexpr auto FA = Preference::kFavourable;

// ---------------------------------------------------------------- fuzzy near/medium/far

TEST(Fuzzy, MembershipsArePartitionOfUnity) {
  const FuzzyParams p;
  for (double d = 0.0; d < 20.0; d += 0.25) {
    const Membership m = fuzzify(d, p);
    EXPECT_NEAR(m.near + m.medium + m.far, 1.0, 1e-12) << d;
    EXPECT_GE(m.near, 0.0);
    EXPECT_GE(m.medium, 0.0);
    EXPECT_GE(m.far, 0.0);
  }
}

TEST(Fuzzy, ClassesAtBreakpointsAndCrossovers) {
  const FuzzyParams p{3.0, 5.0, 8.0, 12.0};
  EXPECT_EQ(classify_distance(0.0, p), kNear);
  EXPECT_EQ(classify_distance(3.0, p), kNear);
  EXPECT_DOUBLE_EQ(fuzzify(3.0, p).near, 1.0);
  // Crossover near/medium at 4 m: equal memberships, the safer class wins.
  EXPECT_DOUBLE_EQ(fuzzify(4.0, p).near, 0.5);
  EXPECT_EQ(classify_distance(4.0, p), kNear);
  EXPECT_EQ(classify_distance(4.001, p), kMedium);
  EXPECT_EQ(classify_distance(8.0, p), kMedium);
  EXPECT_EQ(classify_distance(10.0, p), kMedium);  // crossover medium/far
  EXPECT_EQ(classify_distance(10.001, p), kFar);
  EXPECT_EQ(classify_distance(std::numeric_limits<double>::infinity(), p), kFar);
  EXPECT_EQ(classify_distance(std::numeric_limits<double>::quiet_NaN(), p), kNear);
}

TEST(Fuzzy, RejectsUnorderedBreakpoints) {
  EXPECT_THROW(validate(FuzzyParams{5.0, 4.0, 8.0, 12.0}, "f"), argus::Error);
  EXPECT_THROW(validate(FuzzyParams{1.0, 4.0, 3.0, 12.0}, "f"), argus::Error);
  EXPECT_NO_THROW(validate(FuzzyParams{}, "f"));
}

// ---------------------------------------------------------------- depth clusters

TEST(DepthClusters, NearestClusterIsTheMeanOfItsMembers) {
  // seed 000 Fig. 2: three clusters and a stray point.
  const std::vector<double> d = {10.1, 3.0, 10.0, 3.2, 6.0, 3.1, 9.9, 1.0, 6.1, 6.2};
  const ClusterParams p{3, 0.5, 0.0};
  const auto c = depth_clusters(d, p);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0].mean_m, 3.1, 1e-12);  // 1.0 belongs to no cluster
  EXPECT_EQ(c[0].count, 3u);
  EXPECT_NEAR(c[1].mean_m, 6.1, 1e-12);
  EXPECT_NEAR(c[2].mean_m, 10.0, 1e-12);
  for (const auto& k : c) EXPECT_LE(k.max_m - k.mean_m, p.radius_m);
}

TEST(DepthClusters, TooSparseOrNonFiniteGivesNoCluster) {
  const std::vector<double> d = {1.0, 5.0, std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(), 9.0};
  EXPECT_TRUE(depth_clusters(d, ClusterParams{2, 0.5, 0.0}).empty());
  EXPECT_TRUE(depth_clusters({}, ClusterParams{}).empty());
}

TEST(DepthClusters, RadiusGrowsWithDistance) {
  const std::vector<double> far = {20.0, 21.0, 22.0};
  EXPECT_TRUE(depth_clusters(far, ClusterParams{3, 0.5, 0.0}).empty());
  EXPECT_EQ(depth_clusters(far, ClusterParams{3, 0.5, 0.1}).size(), 1u);
}

// ---------------------------------------------------------------- sensor sectors

Eigen::Vector3d ray(double az_rad, double el_rad) {
  return Eigen::Vector3d(std::cos(el_rad) * std::sin(az_rad), -std::sin(el_rad),
                         std::cos(el_rad) * std::cos(az_rad));
}

TEST(Sensors, AzimuthElevationSigns) {
  const auto ae = azimuth_elevation(ray(10 * kDeg, 5 * kDeg));
  EXPECT_NEAR(ae.azimuth_rad, 10 * kDeg, 1e-12);
  EXPECT_NEAR(ae.elevation_rad, 5 * kDeg, 1e-12);
  // A camera pitched down by 20° sees its optical axis 20° below the level horizon.
  const auto axis = azimuth_elevation(level_from_camera(20 * kDeg) * Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(axis.elevation_rad, -20 * kDeg, 1e-12);
}

TEST(Sensors, DefaultSectorsDivideSixtyDegreesIntoFive) {
  const SensorGeometry g;
  const double az[] = {-27, -15, 0, 15, 27};
  for (int s = 0; s < kSensorCount; ++s) {
    for (int k = 0; k < kSensorCount; ++k) {
      const bool in = in_sector({az[k] * kDeg, 0.0}, g.horizontal[static_cast<std::size_t>(s)], 0.0);
      EXPECT_EQ(in, s == k) << s << " " << k;
    }
  }
  // Ground below the band is not seen by the horizontal sensors, but by the downward one.
  EXPECT_FALSE(in_sector({0.0, -20 * kDeg}, g.horizontal[2], 0.0));
  EXPECT_TRUE(in_sector({0.0, -20 * kDeg}, g.down, 0.0));
}

TEST(Sensors, HeadingOffsetIsClamped) {
  const SensorGeometry g;
  EXPECT_NEAR(heading_azimuth_rad(ray(5 * kDeg, 0), true, g), 5 * kDeg, 1e-12);
  EXPECT_NEAR(heading_azimuth_rad(ray(40 * kDeg, 0), true, g), g.max_heading_offset_rad, 1e-12);
  EXPECT_EQ(heading_azimuth_rad(ray(5 * kDeg, 0), false, g), 0.0);
  EXPECT_EQ(heading_azimuth_rad(-ray(5 * kDeg, 0), true, g), 0.0);  // backwards
}

TEST(Sensors, ReadingTakesTheNearestClusterAndEncodesIt) {
  const SensorGeometry g;
  std::vector<AzimuthElevation> rays;
  std::vector<double> dist;
  for (int i = 0; i < 5; ++i) {  // a pillar at 3 m and a wall at 15 m in the front sector
    rays.push_back({(i - 2) * kDeg, 0.0});
    dist.push_back(3.0 + 0.05 * i);
    rays.push_back({(i - 2) * kDeg, 2 * kDeg});
    dist.push_back(15.0);
  }
  rays.push_back({-20 * kDeg, 0.0});  // outside the front sector
  dist.push_back(1.0);
  const EncodingParams enc;
  const SensorReading r = read_sensor(g.horizontal[2], rays, dist, {}, ClusterParams{}, enc);
  EXPECT_EQ(r.points, 10u);
  EXPECT_EQ(r.clusters, 2u);
  EXPECT_TRUE(r.has_cluster);
  EXPECT_NEAR(r.distance_m, 3.1, 1e-12);
  EXPECT_EQ(r.distance_class, kNear);
  // An empty sector gets the configured class; dynamic points cap far at medium.
  const SensorReading e = read_sensor(g.horizontal[0], {}, {}, {}, ClusterParams{}, enc);
  EXPECT_FALSE(e.has_cluster);
  EXPECT_TRUE(e.class_from_empty);
  EXPECT_EQ(e.distance_class, enc.empty_class);
  std::vector<double> far(rays.size(), 30.0);
  const std::vector<AzimuthElevation> dyn(3, AzimuthElevation{0.0, 0.0});
  const SensorReading f = read_sensor(g.horizontal[2], rays, far, dyn, ClusterParams{}, enc);
  EXPECT_EQ(f.dynamic_points, 3u);
  EXPECT_TRUE(f.class_capped_by_dynamic);
  EXPECT_EQ(f.distance_class, kMedium);
  EXPECT_FALSE(f.class_near_by_dynamic);
  // dynamic_points_for_near (8) of them make the sector near whatever its static depth; none
  // outside the sector count.
  std::vector<AzimuthElevation> many(8, AzimuthElevation{0.0, 0.0});
  const SensorReading n = read_sensor(g.horizontal[2], rays, far, many, ClusterParams{}, enc);
  EXPECT_TRUE(n.class_near_by_dynamic);
  EXPECT_EQ(n.distance_class, kNear);
  many.assign(8, AzimuthElevation{-60 * kDeg, 0.0});
  const SensorReading o = read_sensor(g.horizontal[2], rays, far, many, ClusterParams{}, enc);
  EXPECT_EQ(o.dynamic_points, 0u);
  EXPECT_FALSE(o.class_near_by_dynamic);
  EncodingParams off = enc;
  off.dynamic_points_for_near = 0;
  many.assign(8, AzimuthElevation{0.0, 0.0});
  EXPECT_EQ(read_sensor(g.horizontal[2], rays, far, many, ClusterParams{}, off).distance_class, kMedium);
}

TEST(Sensors, DownwardDistanceIsHeightAboveGround) {
  // Camera 1.5 m above flat ground: every ground point measures 1.5 m.
  for (const double el : {-15.0, -30.0, -60.0}) {
    const Eigen::Vector3d r = ray(7 * kDeg, el * kDeg);
    const double range = 1.5 / std::sin(-el * kDeg);
    EXPECT_NEAR(height_above_point_m(r, range), 1.5, 1e-12);
  }
}

// ---------------------------------------------------------------- vote, seed 000 Table 3

TEST(Vote, ReproducesSeedTable3) {
  // "Suppose the fuzzy distance values of the five directional sensors (from left to right)
  // are near, far, far, medium and near" (seed 000 §6.3).
  const VoteTable t = vote({kNear, kFar, kFar, kMedium, kNear}, VoteParams{});
  const PreferenceRow expected[kSensorCount] = {
      {NA, AC, FA, AC, AC},  // far left  near
      {AC, FA, AC, AC, AC},  // left      far
      {AC, AC, FA, AC, AC},  // front     far
      {AC, AC, FA, AC, AC},  // right     medium
      {AC, AC, FA, AC, NA},  // far right near
  };
  for (int s = 0; s < kSensorCount; ++s) {
    for (int d = 0; d < kDirectionCount; ++d) {
      EXPECT_EQ(t.rows[static_cast<std::size_t>(s)][static_cast<std::size_t>(d)],
                expected[s][d])
          << "sensor " << s << " direction " << d;
    }
  }
  // "All sensors": 4 ACs 1 NA | 4 ACs 1 FA | 1 AC 4 FAs | 5 ACs | 1 NA 4 ACs.
  const int fa[] = {0, 1, 4, 0, 0}, ac[] = {4, 4, 1, 5, 4}, na[] = {1, 0, 0, 0, 1};
  for (int d = 0; d < kDirectionCount; ++d) {
    const auto di = static_cast<std::size_t>(d);
    EXPECT_EQ(t.favourable[di], fa[d]) << d;
    EXPECT_EQ(t.acceptable[di], ac[d]) << d;
    EXPECT_EQ(t.not_acceptable[di], na[d]) << d;
  }
  EXPECT_EQ(column_summary(t, Direction::kLeft), "4 AC 1 NA");
  EXPECT_EQ(column_summary(t, Direction::kForwardLeft), "1 FA 4 AC");
  EXPECT_EQ(column_summary(t, Direction::kForward), "4 FA 1 AC");
  EXPECT_EQ(column_summary(t, Direction::kForwardRight), "5 AC");
  EXPECT_EQ(column_summary(t, Direction::kRight), "4 AC 1 NA");
  // "the highest preference value is achieved for the forward direction", whatever side the
  // goal is on (no tie here).
  for (int g = 0; g < kDirectionCount; ++g) {
    const Choice c = choose_direction(t, static_cast<Direction>(g));
    ASSERT_TRUE(c.found);
    EXPECT_EQ(c.direction, Direction::kForward);
    EXPECT_FALSE(c.tie);
  }
  // The same without the NA veto: forward still wins on the score alone.
  VoteParams no_veto;
  no_veto.not_acceptable_vetoes = false;
  const VoteTable u = vote({kNear, kFar, kFar, kMedium, kNear}, no_veto);
  EXPECT_EQ(u.score[0], 4);
  EXPECT_EQ(u.score[2], 9);
  EXPECT_EQ(choose_direction(u, Direction::kForward).direction, Direction::kForward);
}

TEST(Vote, FrontalObstacleTurnsTowardsTheOpenSide) {
  // Obstacle ahead and to the right, open on the left.
  const VoteTable t = vote({kFar, kFar, kNear, kNear, kNear}, VoteParams{});
  EXPECT_FALSE(t.allowed[2]);
  const Choice c = choose_direction(t, Direction::kForward);
  ASSERT_TRUE(c.found);
  EXPECT_EQ(c.direction, Direction::kForwardLeft);
  // Mirror image.
  const Choice m =
      choose_direction(vote({kNear, kNear, kNear, kFar, kFar}, VoteParams{}), Direction::kForward);
  EXPECT_EQ(m.direction, Direction::kForwardRight);
}

TEST(Vote, TiesGoTowardsTheGoal) {
  // All far: every direction has one FA and four AC.
  const VoteTable t = vote({kFar, kFar, kFar, kFar, kFar}, VoteParams{});
  for (int d = 0; d < kDirectionCount; ++d) EXPECT_EQ(t.score[static_cast<std::size_t>(d)], 6);
  EXPECT_EQ(choose_direction(t, Direction::kRight).direction, Direction::kRight);
  EXPECT_EQ(choose_direction(t, Direction::kForward).direction, Direction::kForward);
  EXPECT_TRUE(choose_direction(t, Direction::kLeft).tie);
}

TEST(Vote, EverythingNearVetoesEverything) {
  const VoteTable t = vote({kNear, kNear, kNear, kNear, kNear}, VoteParams{});
  EXPECT_FALSE(choose_direction(t, Direction::kForward).found);
}

TEST(Vote, EveryTableRowFollowsTheSeedDefinitions) {
  // far: own direction FA; near: own direction NA (seed 000 §6.2, items 1-3).
  const PreferenceTables t = seed_preference_tables();
  for (int s = 0; s < kSensorCount; ++s) {
    const auto si = static_cast<std::size_t>(s);
    EXPECT_EQ(t.row(static_cast<SensorId>(s), kFar)[si], FA);
    EXPECT_EQ(t.row(static_cast<SensorId>(s), kNear)[si], NA);
    EXPECT_EQ(t.row(static_cast<SensorId>(s), kMedium)[si], AC);
  }
}

// ---------------------------------------------------------------- height control, Table 4

TEST(HeightControl, SeedTable4) {
  using A = HeightAction;
  using V = VerticalMotion;
  EXPECT_EQ(height_action(V::kUp, kNear), A::kNoChange);
  EXPECT_EQ(height_action(V::kUp, kMedium), A::kDecreaseRising);
  EXPECT_EQ(height_action(V::kUp, kFar), A::kDecreaseRising);
  EXPECT_EQ(height_action(V::kZero, kNear), A::kIncreaseRising);
  EXPECT_EQ(height_action(V::kZero, kMedium), A::kNoChange);
  EXPECT_EQ(height_action(V::kZero, kFar), A::kIncreaseSinking);
  EXPECT_EQ(height_action(V::kDown, kNear), A::kIncreaseRising);
  EXPECT_EQ(height_action(V::kDown, kMedium), A::kIncreaseRising);
  EXPECT_EQ(height_action(V::kDown, kFar), A::kNoChange);
}

TEST(HeightControl, VerticalMotionBoundaries) {
  EXPECT_EQ(vertical_motion(0.1, 0.1), VerticalMotion::kZero);
  EXPECT_EQ(vertical_motion(0.1000001, 0.1), VerticalMotion::kUp);
  EXPECT_EQ(vertical_motion(-0.1, 0.1), VerticalMotion::kZero);
  EXPECT_EQ(vertical_motion(-0.1000001, 0.1), VerticalMotion::kDown);
  EXPECT_EQ(vertical_motion(std::nan(""), 0.1), VerticalMotion::kZero);
}

TEST(HeightControl, GroundClassBoundariesDriveTheTable) {
  const HeightParams p;  // ground breakpoints 1.0, 1.3, 1.7, 2.2 m
  // Crossover near/medium at 1.15 m, medium/far at 1.95 m.
  EXPECT_EQ(height_action(VerticalMotion::kZero, classify_distance(1.15, p.ground)),
            HeightAction::kIncreaseRising);
  EXPECT_EQ(height_action(VerticalMotion::kZero, classify_distance(1.16, p.ground)),
            HeightAction::kNoChange);
  EXPECT_EQ(height_action(VerticalMotion::kZero, classify_distance(1.95, p.ground)),
            HeightAction::kNoChange);
  EXPECT_EQ(height_action(VerticalMotion::kZero, classify_distance(1.96, p.ground)),
            HeightAction::kIncreaseSinking);
}

TEST(HeightControl, ActionsChangeTheVerticalSpeed) {
  const HeightParams p;  // step 0.1, limit 0.5
  EXPECT_NEAR(apply_height_action(0.0, HeightAction::kIncreaseRising, p), 0.1, 1e-12);
  EXPECT_NEAR(apply_height_action(0.0, HeightAction::kIncreaseSinking, p), -0.1, 1e-12);
  EXPECT_NEAR(apply_height_action(0.25, HeightAction::kDecreaseRising, p), 0.15, 1e-12);
  EXPECT_NEAR(apply_height_action(0.05, HeightAction::kDecreaseRising, p), 0.0, 1e-12);
  EXPECT_NEAR(apply_height_action(-0.2, HeightAction::kDecreaseRising, p), -0.2, 1e-12);
  EXPECT_NEAR(apply_height_action(0.3, HeightAction::kNoChange, p), 0.3, 1e-12);
  EXPECT_NEAR(apply_height_action(0.5, HeightAction::kIncreaseRising, p), 0.5, 1e-12);
  EXPECT_NEAR(apply_height_action(std::nan(""), HeightAction::kNoChange, p), 0.0, 1e-12);
}

// ---------------------------------------------------------------- view control

TEST(ViewControl, YawFollowsTheFlightDirection) {
  const SensorGeometry g;
  const double yaw = 1.0;
  EXPECT_NEAR(yaw_reference_rad(yaw, direction_azimuth_rad(Direction::kForward, 0.0, g), 1.0),
              yaw, 1e-12);
  // Left is counter-clockwise: the yaw grows.
  EXPECT_NEAR(yaw_reference_rad(yaw, direction_azimuth_rad(Direction::kLeft, 0.0, g), 1.0),
              yaw + 24 * kDeg, 1e-12);
  EXPECT_NEAR(
      yaw_reference_rad(yaw, direction_azimuth_rad(Direction::kForwardRight, 0.05, g), 1.0),
      yaw - 12 * kDeg - 0.05, 1e-12);
  EXPECT_NEAR(yaw_reference_rad(yaw, 1.0, 0.2), yaw - 0.2, 1e-12);  // limited
  EXPECT_NEAR(yaw_reference_rad(3.1, -0.2, 1.0), 3.3 - 2 * std::numbers::pi, 1e-12);  // wrapped
}

TEST(ViewControl, GoalDirection) {
  const SensorGeometry g;
  EXPECT_EQ(direction_towards(0.0, 0.0, g), Direction::kForward);
  EXPECT_EQ(direction_towards(-13 * kDeg, 0.0, g), Direction::kForwardLeft);
  EXPECT_EQ(direction_towards(100 * kDeg, 0.0, g), Direction::kRight);
  EXPECT_EQ(direction_towards(-170 * kDeg, 0.0, g), Direction::kLeft);
}

}  // namespace
}  // namespace argus::nav::ego
