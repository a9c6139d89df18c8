// The whole per-frame step of the egomotion_sensors strategy (seed 000 §3-6): robustness on
// bad input, decisions on synthetic flow fields with known motion and depths, and on image
// pairs rendered from the OBSTACLE_COURSE world; determinism.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "common/core/error.hpp"
#include "common/world/renderer.hpp"
#include "common/world/world.hpp"
#include "services/uav_navigator/core/egomotion_sensors/strategy.hpp"
#include "world.pb.h"

namespace argus::nav::ego {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ForwardCamera small_camera() {
  ForwardCamera c;
  c.width_px = 320;
  c.height_px = 240;
  c.fx = c.fy = 160.0 / std::tan(30 * kDeg);  // 60° horizontal field of view
  c.cx = 159.5;
  c.cy = 119.5;
  return c;
}

VehicleView moving_view(int64_t stamp_ns, double speed_mps) {
  VehicleView v;
  v.stamp_ns = stamp_ns;
  v.position_m = Eigen::Vector3d(0.0, 0.0, 1.5);
  v.velocity_world_mps = Eigen::Vector3d(speed_mps, 0.0, 0.0);
  return v;
}

// ---------------------------------------------------------------- robustness

TEST(Strategy, FirstFrameAndBadInputHover) {
  EgomotionSensors s;
  const ForwardCamera cam = small_camera();
  const Goal goal{50.0, 0.0};
  cv::Mat grey(cam.height_px, cam.width_px, CV_8UC1);
  cv::randu(grey, 0, 255);

  StepResult r = s.step(grey, moving_view(0, 1.0), cam, goal);
  EXPECT_EQ(r.command.mode, CommandMode::kHold);
  EXPECT_EQ(r.diagnostics.reason, Reason::kFirstFrame);
  EXPECT_TRUE(r.command.hold_altitude);
  EXPECT_DOUBLE_EQ(r.command.altitude_m, 1.5);

  r = s.step(cv::Mat(), moving_view(40'000'000, 1.0), cam, goal);
  EXPECT_EQ(r.diagnostics.reason, Reason::kBadFrame);
  r = s.step(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), moving_view(40'000'000, 1.0), cam, goal);
  EXPECT_EQ(r.diagnostics.reason, Reason::kBadFrame);
  cv::Mat colour(cam.height_px, cam.width_px, CV_8UC3, cv::Scalar(0, 0, 0));
  r = s.step(colour, moving_view(40'000'000, 1.0), cam, goal);
  EXPECT_EQ(r.diagnostics.reason, Reason::kBadFrame);

  VehicleView nan_view = moving_view(40'000'000, 1.0);
  nan_view.yaw_rad = std::nan("");
  r = s.step(grey, nan_view, cam, goal);
  EXPECT_EQ(r.diagnostics.reason, Reason::kBadState);
  EXPECT_EQ(r.command.mode, CommandMode::kHold);
  EXPECT_TRUE(std::isfinite(r.command.yaw_ref_rad));

  ForwardCamera bad = cam;
  bad.fx = 0.0;
  r = s.step(grey, moving_view(40'000'000, 1.0), bad, goal);
  EXPECT_EQ(r.diagnostics.reason, Reason::kBadCamera);

  r = s.step(grey, moving_view(0, 1.0), cam, goal);  // same stamp as the kept frame
  EXPECT_EQ(r.diagnostics.reason, Reason::kBadStamp);
  EXPECT_EQ(r.command.mode, CommandMode::kHold);
}

TEST(Strategy, FlatImageHasTooFewPoints) {
  EgomotionSensors s;
  const ForwardCamera cam = small_camera();
  const cv::Mat flat(cam.height_px, cam.width_px, CV_8UC1, cv::Scalar(128));
  (void)s.step(flat, moving_view(0, 1.0), cam, {});
  const StepResult r = s.step(flat, moving_view(40'000'000, 1.0), cam, {});
  EXPECT_EQ(r.diagnostics.reason, Reason::kTooFewPoints);
  EXPECT_EQ(r.command.mode, CommandMode::kHold);
  EXPECT_EQ(r.diagnostics.tracked_points, 0u);
}

TEST(Strategy, RejectsBadParams) {
  EgomotionSensorsParams p;
  p.min_static_points = 3;
  EXPECT_THROW(EgomotionSensors{p}, argus::Error);
  p = {};
  p.selection.window_px = 4;
  EXPECT_THROW(EgomotionSensors{p}, argus::Error);
  p = {};
  p.vote.acceptable_score = 5;
  EXPECT_THROW(EgomotionSensors{p}, argus::Error);
}

// ---------------------------------------------------------------- synthetic flow fields

struct Scene3d {
  std::vector<Eigen::Vector3d> static_points;   // camera frame at t0 [m]
  std::vector<Eigen::Vector3d> dynamic_points;  // moving by dynamic_step_m per frame
  Eigen::Vector3d dynamic_step_m = Eigen::Vector3d::Zero();
};

/// A corridor scene seen from a camera 1.5 m above flat ground: ground points, far points
/// straight on, and (optionally) a wall `wall_m` ahead closing the view from `wall_edge_deg`
/// (azimuth) to the right.
Scene3d corridor(double wall_m, double wall_edge_deg, double ground_height_m = 1.5) {
  Scene3d s;
  for (int i = -14; i <= 14; ++i) {
    for (int j = -4; j <= 8; ++j) {
      const double az = i * 2.0 * kDeg;
      const double el = j * 1.5 * kDeg;
      const bool wall = wall_m > 0.0 && az >= wall_edge_deg * kDeg;
      const double range = wall ? wall_m / std::cos(az) : 40.0 + 0.5 * j;
      s.static_points.push_back(range * Eigen::Vector3d(std::cos(el) * std::sin(az),
                                                        -std::sin(el),
                                                        std::cos(el) * std::cos(az)));
    }
  }
  for (int i = -12; i <= 12; ++i) {  // ground: y = +height (camera y down)
    for (int z = 4; z <= 9; ++z) {
      s.static_points.emplace_back(0.35 * i, ground_height_m, 0.8 * z);
    }
  }
  return s;
}

/// Flow of the scene for a camera translating by `t_step_m` (camera frame) in one frame.
void project(const Scene3d& s, const ForwardCamera& c, const Eigen::Vector3d& t_step_m,
             std::vector<Eigen::Vector2d>& p, std::vector<Eigen::Vector2d>& v) {
  const auto px = [&](const Eigen::Vector3d& X) {
    return Eigen::Vector2d(c.fx * X.x() / X.z() + c.cx, c.fy * X.y() / X.z() + c.cy);
  };
  const auto add = [&](const Eigen::Vector3d& X0, const Eigen::Vector3d& X1) {
    const Eigen::Vector2d a = px(X0), b = px(X1);
    if (a.x() < 0 || a.y() < 0 || a.x() > c.width_px - 1 || a.y() > c.height_px - 1) return;
    p.push_back(a);
    v.push_back(b - a);
  };
  for (const auto& X : s.static_points) add(X, X - t_step_m);
  for (const auto& X : s.dynamic_points) add(X, X - t_step_m + s.dynamic_step_m);
}

StepResult decide_on(const Scene3d& scene, double speed_mps, const Goal& goal,
                     DecisionMemory& memory) {
  const ForwardCamera cam = small_camera();
  const double dt = 0.04;
  std::vector<Eigen::Vector2d> p, v;
  project(scene, cam, Eigen::Vector3d(0, 0, speed_mps * dt), p, v);
  StepResult r;
  r.diagnostics.dt_s = dt;
  r.diagnostics.tracked_points = p.size();
  const EgomotionSensorsParams params;
  r.command = decide(FlowObservation{p, v, dt}, moving_view(40'000'000, speed_mps), cam, goal,
                     params, memory, r.diagnostics);
  return r;
}

TEST(Decide, OpenCorridorFliesForwardAtCruiseSpeed) {
  DecisionMemory mem;
  const StepResult r = decide_on(corridor(0.0, 0.0), 1.0, Goal{50.0, 0.0}, mem);
  ASSERT_EQ(r.diagnostics.reason, Reason::kDecided) << r.diagnostics.why;
  EXPECT_EQ(r.command.mode, CommandMode::kFly);
  EXPECT_EQ(r.diagnostics.direction, Direction::kForward) << r.diagnostics.why;
  EXPECT_NEAR(r.command.yaw_ref_rad, 0.0, 0.05);
  EXPECT_DOUBLE_EQ(r.command.forward_speed_mps, 1.0);
  // Egomotion: straight forward.
  EXPECT_GT(r.diagnostics.t_direction.z(), 0.99);
  EXPECT_LT(r.diagnostics.omega_rad_s.norm(), 0.01);
  // The ground at 1.5 m is medium for the default height classes: keep the height.
  EXPECT_TRUE(r.diagnostics.down.has_cluster);
  EXPECT_NEAR(r.diagnostics.down.distance_m, 1.5, 0.1);
  EXPECT_EQ(r.diagnostics.height_action, HeightAction::kNoChange);
  EXPECT_DOUBLE_EQ(r.command.vertical_speed_mps, 0.0);
}

TEST(Decide, FrontalObstacleTurnsAwayFromIt) {
  // A wall 3.5 m ahead covering the front and everything to its right; open on the left.
  DecisionMemory mem;
  const StepResult r = decide_on(corridor(3.5, -3.0), 1.0, Goal{50.0, 0.0}, mem);
  ASSERT_EQ(r.diagnostics.reason, Reason::kDecided) << r.diagnostics.why;
  const auto& d = r.diagnostics;
  EXPECT_EQ(d.sensors[2].distance_class, DistanceClass::kNear) << d.why;
  EXPECT_NEAR(d.sensors[2].distance_m, 3.5, 0.4);
  EXPECT_EQ(d.sensors[0].distance_class, DistanceClass::kFar) << d.why;
  EXPECT_FALSE(d.vote.allowed[static_cast<std::size_t>(Direction::kForward)]);
  EXPECT_TRUE(d.direction == Direction::kForwardLeft || d.direction == Direction::kLeft)
      << d.why;
  EXPECT_GT(r.command.yaw_ref_rad, 0.1);  // turns left, counter-clockwise
  EXPECT_TRUE(mem.front_was_near);
}

TEST(Decide, LowGroundMakesItClimb) {
  DecisionMemory mem;
  const StepResult r = decide_on(corridor(0.0, 0.0, 0.8), 1.0, Goal{50.0, 0.0}, mem);
  ASSERT_EQ(r.diagnostics.reason, Reason::kDecided) << r.diagnostics.why;
  EXPECT_EQ(r.diagnostics.down.distance_class, DistanceClass::kNear);
  EXPECT_EQ(r.diagnostics.vertical_motion, VerticalMotion::kZero);
  EXPECT_EQ(r.diagnostics.height_action, HeightAction::kIncreaseRising);
  EXPECT_NEAR(r.command.vertical_speed_mps, 0.1, 1e-12);
  EXPECT_FALSE(r.command.hold_altitude);
}

TEST(Decide, MovingObjectPointsAreDynamic) {
  Scene3d s = corridor(0.0, 0.0);
  for (int i = 0; i < 12; ++i) {  // a 1 m object 12 m ahead crossing at 5 m/s
    for (int j = 0; j < 3; ++j) s.dynamic_points.emplace_back(-1.0 + 0.1 * i, -0.3 * j, 12.0);
  }
  s.dynamic_step_m = Eigen::Vector3d(0.2, 0.0, 0.0);
  DecisionMemory mem;
  const StepResult r = decide_on(s, 1.0, Goal{50.0, 0.0}, mem);
  ASSERT_EQ(r.diagnostics.reason, Reason::kDecided) << r.diagnostics.why;
  // All 36 mover points leave the static class (seed 000 §4); with no other independent
  // motion in view the library splits them between dynamic and outlier.
  EXPECT_GE(r.diagnostics.dynamic_points + r.diagnostics.outlier_points, 34u);
  EXPECT_LE(r.diagnostics.static_points, r.diagnostics.tracked_points - 34u);
  EXPECT_EQ(r.diagnostics.direction, Direction::kForward) << r.diagnostics.why;
}

TEST(Decide, StandingStillProbesThenHoldsWhenTheFrontWasNear) {
  DecisionMemory mem;
  StepResult r = decide_on(corridor(0.0, 0.0), 0.05, Goal{50.0, 0.0}, mem);
  EXPECT_EQ(r.diagnostics.reason, Reason::kProbing) << r.diagnostics.why;
  EXPECT_EQ(r.command.mode, CommandMode::kFly);
  EXPECT_DOUBLE_EQ(r.command.forward_speed_mps, 0.5);
  mem.front_was_near = true;
  r = decide_on(corridor(0.0, 0.0), 0.05, Goal{50.0, 0.0}, mem);
  EXPECT_EQ(r.diagnostics.reason, Reason::kTranslationUnobservable);
  EXPECT_EQ(r.command.mode, CommandMode::kHold);
}

TEST(Decide, SameInputsSameOutputs) {
  DecisionMemory m1, m2;
  const StepResult a = decide_on(corridor(3.5, -3.0), 1.0, Goal{50.0, 0.0}, m1);
  const StepResult b = decide_on(corridor(3.5, -3.0), 1.0, Goal{50.0, 0.0}, m2);
  EXPECT_EQ(a.diagnostics.why, b.diagnostics.why);
  EXPECT_EQ(a.command.yaw_ref_rad, b.command.yaw_ref_rad);
  EXPECT_EQ(a.diagnostics.omega_rad_s, b.diagnostics.omega_rad_s);
  EXPECT_EQ(a.diagnostics.t_direction, b.diagnostics.t_direction);
}

// ---------------------------------------------------------------- rendered obstacle course

// 3 m/s at 25 Hz: 12 cm between the frames. At 1 m/s (4 cm) the linear egomotion of the
// 60° view confuses a few degrees of translation with rotation and the depths are too short.
constexpr double kSpeed = 3.0;
class RenderedCourse : public ::testing::Test {
 protected:
  RenderedCourse() : world_(config()), renderer_(world_, world::render_params(config())) {}

  static config::WorldConfig config() {
    config::WorldConfig c;
    c.set_scene(config::WorldConfig::OBSTACLE_COURSE);
    c.mutable_obstacle_course()->set_pillars(0);
    c.mutable_obstacle_course()->set_mover_speed_mps(0.0);
    return c;
  }

  cv::Mat grey_at(double x_m, double y_m, const ForwardCamera& cam) {
    world::PinholeCamera pc;
    pc.fx_px = cam.fx;
    pc.fy_px = cam.fy;
    pc.cx_px = cam.cx;
    pc.cy_px = cam.cy;
    pc.width_px = cam.width_px;
    pc.height_px = cam.height_px;
    cv::Mat bgr, grey;
    const auto st = renderer_.render(
        world::camera_pose(Eigen::Vector3d(x_m, y_m, 1.5), 0.0, 0.0), pc, 0.0, bgr);
    EXPECT_EQ(st, world::Status::kOk);
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }

  /// Two frames 40 ms apart at 1 m/s along +x, the second at x_m.
  StepResult fly_pair(EgomotionSensors& s, double x_m, double speed_mps) {
    const ForwardCamera cam = small_camera();
    const Goal goal{58.0, 0.0};
    VehicleView v0 = moving_view(0, speed_mps), v1 = moving_view(40'000'000, speed_mps);
    const double step_m = speed_mps * 0.04;
    v0.position_m.x() = x_m - step_m;
    v1.position_m.x() = x_m;
    (void)s.step(grey_at(x_m - step_m, 0.0, cam), v0, cam, goal);
    return s.step(grey_at(x_m, 0.0, cam), v1, cam, goal);
  }

  world::World world_;
  world::Renderer renderer_;
};

TEST_F(RenderedCourse, FrontalObstacleMakesTheVoteTurnLeft) {
  // The frontal obstacle of the course (x = 45 m) closes y in [-5, 1]; the gap is at +y, to
  // the left when flying along +x. 3.5 m before it the front sensor must see it near.
  EgomotionSensors s;
  const StepResult r = fly_pair(s, 41.5, kSpeed);
  const auto& d = r.diagnostics;
  ASSERT_EQ(d.reason, Reason::kDecided) << d.why << " tracked " << d.tracked_points << " static "
                                       << d.static_points << " t " << d.t_direction.transpose()
                                       << " w " << d.omega_rad_s.transpose();
  EXPECT_GT(d.tracked_points, 50u);
  EXPECT_GT(d.static_points, d.tracked_points / 2);
  EXPECT_GT(d.t_direction.z(), 0.9);
  EXPECT_EQ(d.sensors[2].distance_class, DistanceClass::kNear) << d.why;
  EXPECT_TRUE(d.direction == Direction::kForwardLeft || d.direction == Direction::kLeft)
      << d.why;
  EXPECT_GT(r.command.yaw_ref_rad, 0.1) << d.why;
}

TEST_F(RenderedCourse, SameFramesSameOutputs) {
  EgomotionSensors a, b;
  const StepResult ra = fly_pair(a, 41.5, kSpeed);
  const StepResult rb = fly_pair(b, 41.5, kSpeed);
  EXPECT_EQ(ra.diagnostics.why, rb.diagnostics.why);
  EXPECT_EQ(ra.command.yaw_ref_rad, rb.command.yaw_ref_rad);
  EXPECT_EQ(ra.command.forward_speed_mps, rb.command.forward_speed_mps);
  EXPECT_EQ(ra.command.vertical_speed_mps, rb.command.vertical_speed_mps);
  EXPECT_EQ(ra.diagnostics.tracked_points, rb.diagnostics.tracked_points);
  EXPECT_EQ(ra.diagnostics.omega_rad_s, rb.diagnostics.omega_rad_s);
}

// ---------------------------------------------------------------- ranges from the vehicle state

/// Median |range − truth| / truth of eq. (20) with the camera motion of the vehicle state,
/// on LK points of two frames rendered `baseline` frames of 40 ms apart at 1 m/s (the seed
/// 002 cruise), the second one pitched by `pitch_step_rad` more (a vehicle rotating).
class RangesFromVehicleMotion : public RenderedCourse {
 protected:
  cv::Mat grey_pose(const VehicleView& v, const ForwardCamera& cam) {
    world::PinholeCamera pc;
    pc.fx_px = cam.fx;
    pc.fy_px = cam.fy;
    pc.cx_px = cam.cx;
    pc.cy_px = cam.cy;
    pc.width_px = cam.width_px;
    pc.height_px = cam.height_px;
    cv::Mat bgr, grey;
    EXPECT_EQ(renderer_.render(camera_pose_of(v, cam), pc, 0.0, bgr), world::Status::kOk);
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }
  static Eigen::Isometry3d camera_pose_of(const VehicleView& v, const ForwardCamera& cam) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = world_from_body(v) * body_from_camera(cam.pitch_down_rad);
    T.translation() = v.position_m + world_from_body(v) * Eigen::Vector3d(cam.mount_forward_m, 0, 0);
    return T;
  }

  double median_relative_error(int baseline, double pitch_step_rad, std::size_t* n_out) {
    ForwardCamera cam = small_camera();
    cam.pitch_down_rad = 5 * kDeg;
    VehicleView a = moving_view(0, 1.0), b = moving_view(40'000'000 * baseline, 1.0);
    a.position_m = Eigen::Vector3d(30.0, 0.0, 1.5);
    b.position_m = a.position_m + Eigen::Vector3d(0.04 * baseline, 0.0, 0.0);
    b.pitch_rad = pitch_step_rad;
    const cv::Mat ga = grey_pose(a, cam), gb = grey_pose(b, cam);
    const auto pts = vision::select_points(ga, {});
    const auto tracked = vision::track_points(ga, gb, pts, {});
    std::vector<Eigen::Vector2d> p, v;
    for (const auto& t : tracked) {
      if (t.status != vision::TrackStatus::kOk) continue;
      p.emplace_back(t.p.x, t.p.y);
      const double dt_s = 0.04 * baseline;
      v.emplace_back((t.q.x - t.p.x) / dt_s, (t.q.y - t.p.y) / dt_s);
    }
    const auto sph = estimation::image_flow_to_sphere(p, v, cam.fx, {cam.cx, cam.cy});
    const CameraMotion m = camera_motion(a, b, cam);
    const std::vector<double> r = ranges_given_motion_m(sph.u, sph.u_dot, m, 2 * kDeg);
    const Eigen::Isometry3d T = camera_pose_of(a, cam);
    std::vector<double> err;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (!std::isfinite(r[i])) continue;
      world::RayHit hit;
      if (world_.ray_cast(T.translation(), T.linear() * sph.u[i], 100.0, 0.0, hit) !=
              world::Status::kOk || !hit.hit) continue;
      err.push_back(std::abs(r[i] - hit.distance_m) / hit.distance_m);
    }
    *n_out = err.size();
    if (err.empty()) return 1e9;

    std::nth_element(err.begin(), err.begin() + static_cast<long>(err.size() / 2), err.end());
    return err[err.size() / 2];
  }
};

TEST_F(RangesFromVehicleMotion, ThreeFrameBaselineMatchesTheWorldAtOneMetrePerSecond) {
  // Measured (this test): median |error| 0.39 over 1 frame (4 cm), 0.09 over 3 frames
  // (12 cm, signed median -0.01): why EgomotionSensorsParams::baseline_frames is 3.
  std::size_t n = 0;
  const double e1 = median_relative_error(1, 0.0, &n);
  const double e3 = median_relative_error(3, 0.0, &n);
  EXPECT_GT(n, 50u);
  EXPECT_LT(e3, 0.15) << "median relative range error, 3 frames";
  EXPECT_LT(e3, 0.5 * e1) << "the longer baseline must be clearly more accurate";
  const double er = median_relative_error(3, 0.9 * kDeg, &n);
  EXPECT_LT(er, 0.15) << "3 frames with 0.9 deg of pitch between them (7.5 deg/s)";
  std::printf("median relative range error: 1 frame %.3f, 3 frames %.3f, 3 pitching %.3f\n",
              e1, e3, er);
}


// ------------------------------------------------- epipolar motion separation (known motion)

// Closed form: rays over a 60° view, depths 1-20 m, camera moving forward at 1 m/s and turning
// at 0.2 rad/s. Static flow u̇ = −ω×u − ‖t‖(t̂ − (u·t̂)u)/Z has zero residual at any depth; a
// flow across the epipolar direction, or towards the FOE, has exactly that much.
TEST(EpipolarResiduals, StaticPointsAreZeroAtAnyDepthAndMotionShowsAsItsSize) {
  CameraMotion m;
  m.velocity_mps = {0.1, 0.0, 1.0};
  m.omega_rad_s = {0.0, 0.2, 0.05};
  const Eigen::Vector3d t_hat = m.velocity_mps.normalized();
  std::vector<Eigen::Vector3d> u, u_dot;
  for (int i = 0; i < 50; ++i) {
    const double az = (-25.0 + i) * kDeg, el = (-15.0 + 0.6 * i) * kDeg;
    const Eigen::Vector3d r = Eigen::Vector3d(std::tan(az), std::tan(el), 1.0).normalized();
    const double depth = 1.0 + 0.38 * i;
    u.push_back(r);
    u_dot.push_back(-m.omega_rad_s.cross(r) - m.velocity_mps.norm() * (t_hat - r.dot(t_hat) * r) / depth);
  }
  const std::vector<double> zero = epipolar_residuals_rad_s(u, u_dot, m, 2 * kDeg);
  ASSERT_EQ(zero.size(), u.size());
  for (std::size_t i = 0; i < zero.size(); ++i) EXPECT_LT(zero[i], 1e-12) << i;

  // Point 10: an extra 0.05 rad/s across its epipolar direction; point 20: 0.03 rad/s
  // towards the FOE (a negative depth).
  auto moved = u_dot;
  const Eigen::Vector3d e10 = (t_hat - u[10].dot(t_hat) * u[10]).normalized();
  moved[10] += 0.05 * u[10].cross(e10);
  const Eigen::Vector3d e20 = (t_hat - u[20].dot(t_hat) * u[20]).normalized();
  const double away20 = -(moved[20] + m.omega_rad_s.cross(u[20])).dot(e20);  // > 0 for static
  moved[20] += (away20 + 0.03) * e20;
  const std::vector<double> r = epipolar_residuals_rad_s(u, moved, m, 2 * kDeg);
  EXPECT_NEAR(r[10], 0.05, 1e-12);
  EXPECT_NEAR(r[20], 0.03, 1e-12);

  // Hovering (no translation): the residual is the derotated flow itself.
  CameraMotion hover = m;
  hover.velocity_mps.setZero();
  const std::vector<double> h = epipolar_residuals_rad_s(u, moved, hover, 2 * kDeg);
  EXPECT_NEAR(h[10], (moved[10] + hover.omega_rad_s.cross(u[10])).norm(), 1e-12);

  // §4's thresholds on these residuals: 48 static points with 0.2 px of noise, 2 moving.
  std::vector<double> d_px2;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double px = r[i] * 400.0 * 0.12 + 0.2 * std::sin(1.7 * static_cast<double>(i));  // f 400 px, 120 ms
    d_px2.push_back(px * px);
  }
  const auto sep = estimation::separate_by_residuals(d_px2, {});
  ASSERT_EQ(sep.status, estimation::Status::kOk);
  EXPECT_EQ(sep.labels[10], estimation::PointClass::kDynamic);
  EXPECT_EQ(sep.labels[20], estimation::PointClass::kDynamic);
  EXPECT_EQ(sep.static_count, 48u);
}

}  // namespace
}  // namespace argus::nav::ego
