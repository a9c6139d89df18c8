#include "common/kinematics/pan_tilt_head.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace argus::kinematics {
namespace {

PanTiltHeadGeometry mounted_head() {
  PanTiltHeadGeometry g;
  g.T_world_base = Eigen::Isometry3d::Identity();
  g.T_world_base.translate(Eigen::Vector3d(1.0, -2.0, 3.0));
  g.T_world_base.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  g.baseline_m = 0.2794;
  g.tilt_height_m = 0.15;
  g.eye_forward_m = 0.05;
  return g;
}

// Distance of a point from a camera's optical axis (and whether it lies in front).
double off_axis_m(const Eigen::Isometry3d& T_world_camera, const Eigen::Vector3d& p, bool* in_front) {
  const Eigen::Vector3d c = T_world_camera.inverse() * p;
  *in_front = c.z() > 0;
  return std::hypot(c.x(), c.y());
}

TEST(PanTiltHead, ZeroAnglesLookAlongBaseXWithEyesOnEitherSide) {
  PanTiltHeadGeometry g;
  const EyePoses e = eye_poses(g, HeadAngles{});
  EXPECT_NEAR(e.T_world_left_camera.translation().y(), g.baseline_m / 2, 1e-12);
  EXPECT_NEAR(e.T_world_right_camera.translation().y(), -g.baseline_m / 2, 1e-12);
  // Optical z along world x, optical x (image right) along world −y, optical y (down) −z.
  EXPECT_TRUE(e.T_world_left_camera.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(e.T_world_left_camera.linear().col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(e.T_world_left_camera.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ()));
}

TEST(PanTiltHead, PositiveAnglesTurnLeftLookUpAndConverge) {
  PanTiltHeadGeometry g;
  HeadAngles q;
  q.pan_rad = 0.3;
  EXPECT_GT(eye_poses(g, q).T_world_left_camera.linear().col(2).y(), 0);  // pan left
  q = {};
  q.tilt_rad = 0.3;
  EXPECT_GT(eye_poses(g, q).T_world_left_camera.linear().col(2).z(), 0);  // tilt up
  q = {};
  q.vergence_left_rad = q.vergence_right_rad = 0.1;
  const EyePoses e = eye_poses(g, q);
  EXPECT_LT(e.T_world_left_camera.linear().col(2).y(), 0);   // left eye turns right
  EXPECT_GT(e.T_world_right_camera.linear().col(2).y(), 0);  // right eye turns left
  Eigen::Vector3d p;
  ASSERT_TRUE(fixation_point(e, p));
  EXPECT_NEAR(p.x(), (g.baseline_m / 2) / std::tan(0.1), 1e-9);
  EXPECT_NEAR(p.y(), 0, 1e-12);
}

TEST(PanTiltHead, LookAtPutsTheTargetOnBothOpticalAxes) {
  const PanTiltHeadGeometry g = mounted_head();
  const Eigen::Vector3d targets[] = {{10, 5, 0}, {4, -8, 1.7}, {-3, 6, 8}, {1.5, -2, 1.0}};
  for (const auto& t : targets) {
    HeadAngles q;
    ASSERT_TRUE(look_at(g, t, q));
    const EyePoses e = eye_poses(g, q);
    bool front_l = false, front_r = false;
    EXPECT_LT(off_axis_m(e.T_world_left_camera, t, &front_l), 1e-9);
    EXPECT_LT(off_axis_m(e.T_world_right_camera, t, &front_r), 1e-9);
    EXPECT_TRUE(front_l && front_r);
    EXPECT_NEAR(q.vergence_left_rad, q.vergence_right_rad, 1e-15);
    Eigen::Vector3d p;
    double gap = 1;
    ASSERT_TRUE(fixation_point(e, p, &gap));
    EXPECT_LT((p - t).norm(), 1e-7);
    EXPECT_LT(gap, 1e-9);
  }
}

TEST(PanTiltHead, LookAtRefusesDegenerateTargets) {
  const PanTiltHeadGeometry g = mounted_head();
  HeadAngles q;
  q.pan_rad = 0.123;
  EXPECT_FALSE(look_at(g, Eigen::Vector3d(NAN, 0, 0), q));
  EXPECT_FALSE(look_at(g, g.T_world_base * Eigen::Vector3d(0, 0, 5), q));  // straight above
  EXPECT_EQ(q.pan_rad, 0.123);
}

TEST(PanTiltHead, ParallelAxesHaveNoFixationPoint) {
  Eigen::Vector3d p;
  EXPECT_FALSE(fixation_point(eye_poses(PanTiltHeadGeometry{}, HeadAngles{}), p));
  HeadAngles diverging;
  diverging.vergence_left_rad = diverging.vergence_right_rad = -0.05;
  EXPECT_FALSE(fixation_point(eye_poses(PanTiltHeadGeometry{}, diverging), p));
}

}  // namespace
}  // namespace argus::kinematics
