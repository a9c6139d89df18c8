// The per-frame pipeline: ground plane from point pairs, the foot point on the ground,
// events, bad frames, determinism.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <vector>

#include "common/core/error.hpp"
#include "services/surveillance_tracker/core/surveillance.hpp"

namespace argus::surveillance {
namespace {

constexpr int64_t kPeriodNs = 40'000'000;  // 25 Hz

// A camera looking down at a tilted plane: a true perspective homography image -> ground.
const Eigen::Matrix3d kHGroundImage = (Eigen::Matrix3d() << 0.02, 0.001, -5.0,
                                                            0.0005, -0.03, 15.0,
                                                            0.0, 0.0004, 1.0).finished();

Eigen::Vector2d apply(const Eigen::Matrix3d& H, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = H * p.homogeneous();
  return q.hnormalized();
}

SurveillanceParams params_with_ground() {
  SurveillanceParams p;
  for (const Eigen::Vector2d& px : {Eigen::Vector2d(50, 300), Eigen::Vector2d(600, 310), Eigen::Vector2d(580, 470),
                                   Eigen::Vector2d(40, 460), Eigen::Vector2d(320, 380)}) {
    p.ground.image_points_px.push_back(px);
    p.ground.ground_points_m.push_back(apply(kHGroundImage, px));
  }
  return p;
}

cv::Mat frame_with_box(int x, int y) {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(70));
  if (x >= 0) cv::rectangle(img, cv::Rect(x, y, 20, 50), cv::Scalar(210), cv::FILLED);
  return img;
}

TEST(Surveillance, HomographyFromPointPairsMapsImageToGround) {
  SurveillanceTracker s(params_with_ground());
  ASSERT_NE(s.ground_map(), nullptr);
  EXPECT_LT(s.ground_fit_rms_m(), 1e-9);
  for (const Eigen::Vector2d& px : {Eigen::Vector2d(100, 350), Eigen::Vector2d(500, 420)}) {
    const auto g = s.ground_map()->image_to_ground(px);
    ASSERT_TRUE(g.has_value());
    EXPECT_NEAR((*g - apply(kHGroundImage, px)).norm(), 0.0, 1e-6);
  }
}

TEST(Surveillance, DegenerateGroundPointsAreAConfigError) {
  SurveillanceParams p;
  p.ground.image_points_px = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};  // collinear
  p.ground.ground_points_m = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_THROW(SurveillanceTracker{p}, Error);
  p.ground.image_points_px.resize(3);
  p.ground.ground_points_m.resize(3);
  EXPECT_THROW(SurveillanceTracker{p}, Error);
}

TEST(Surveillance, TrackGroundPositionIsTheFootPointOnTheGround) {
  // GIVEN a target walking 3 px a frame to the right WHEN tracked THEN its ground position is
  // the mapped bottom of its blob (not its centroid) and its ground velocity the mapped motion.
  SurveillanceTracker s(params_with_ground());
  for (int k = 0; k < 10; ++k) s.step(frame_with_box(-1, 0), k * kPeriodNs);
  const FrameResult* r = nullptr;
  const int n = 40;
  for (int k = 0; k < n; ++k) r = &s.step(frame_with_box(100 + 3 * k, 320), (10 + k) * kPeriodNs);
  ASSERT_EQ(r->tracks.size(), 1u);
  const Track& t = r->tracks[0];
  EXPECT_EQ(t.state, TrackState::kConfirmed);
  EXPECT_EQ(t.id, 1u);
  ASSERT_TRUE(t.has_ground);
  const double x_foot = 100 + 3 * (n - 1) + 9.5, y_foot = 369;
  EXPECT_NEAR(t.bottom_px.y(), y_foot, 1.5);
  EXPECT_NEAR(t.bottom_px.x(), x_foot, 2.0);
  const Eigen::Vector2d g_true = apply(kHGroundImage, {x_foot, y_foot});
  EXPECT_LT((t.ground_m - g_true).norm(), 0.08);
  const Eigen::Vector2d v_true =
      (apply(kHGroundImage, {x_foot, y_foot}) - apply(kHGroundImage, {x_foot - 3, y_foot})) / 0.04;
  EXPECT_LT((t.ground_velocity_mps - v_true).norm(), 0.1 * v_true.norm());
  EXPECT_NEAR(t.velocity_px_per_s.x(), 75.0, 3.0);
}

TEST(Surveillance, IntrusionAndExitOfACriticalArea) {
  SurveillanceParams p = params_with_ground();
  // An area around the foot line between image x 200 and 260.
  CriticalArea a;
  a.id = 3;
  for (const Eigen::Vector2d& px : {Eigen::Vector2d(200, 340), Eigen::Vector2d(260, 340), Eigen::Vector2d(260, 400),
                                   Eigen::Vector2d(200, 400)}) {
    a.polygon_m.push_back(apply(kHGroundImage, px));
  }
  p.zones.areas.push_back(a);
  p.zones.inertia_frames = 2;
  SurveillanceTracker s(p);
  for (int k = 0; k < 10; ++k) s.step(frame_with_box(-1, 0), k * kPeriodNs);
  std::vector<ZoneEvent> events;
  std::vector<int> at_frame;
  for (int k = 0; k < 80; ++k) {
    const auto& r = s.step(frame_with_box(100 + 3 * k, 320), (10 + k) * kPeriodNs);
    for (const auto& e : r.events) {
      events.push_back(e);
      at_frame.push_back(k);
    }
  }
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, ZoneEvent::Kind::kIntrusion);
  EXPECT_EQ(events[0].area_id, 3u);
  EXPECT_EQ(events[0].track_id, 1u);
  // The foot x = 109.5 + 3k enters x = 200 at k = 31 (first inside), inertia 2: k = 32.
  EXPECT_NEAR(at_frame[0], 32, 2);
  EXPECT_GT(events[0].ground_velocity_mps.norm(), 0.1);
  EXPECT_EQ(events[1].kind, ZoneEvent::Kind::kExit);
  EXPECT_NEAR(at_frame[1], 52, 2);  // x = 260 passed at k = 51
}

TEST(Surveillance, BadFramesAreCountedAndSkipped) {
  SurveillanceTracker s(SurveillanceParams{});
  EXPECT_FALSE(s.step(cv::Mat(), 0).frame_ok);
  EXPECT_FALSE(s.step(cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)), 1).frame_ok);
  EXPECT_TRUE(s.step(frame_with_box(10, 10), 2).frame_ok);
  EXPECT_EQ(s.counters().rejected_frames, 2u);
  EXPECT_EQ(s.counters().frames, 3u);
}

TEST(Surveillance, SameFramesGiveIdenticalResults) {
  SurveillanceTracker a(params_with_ground()), b(params_with_ground());
  for (int k = 0; k < 50; ++k) {
    const cv::Mat f = frame_with_box(k < 5 ? -1 : 50 + 4 * k, 300);
    const auto& ra = a.step(f, k * kPeriodNs);
    const auto& rb = b.step(f, k * kPeriodNs);
    ASSERT_EQ(ra.tracks.size(), rb.tracks.size());
    for (std::size_t i = 0; i < ra.tracks.size(); ++i) {
      EXPECT_EQ(ra.tracks[i].id, rb.tracks[i].id);
      EXPECT_EQ(ra.tracks[i].ground_m, rb.tracks[i].ground_m);
      EXPECT_EQ(ra.tracks[i].centroid_px, rb.tracks[i].centroid_px);
    }
  }
}

}  // namespace
}  // namespace argus::surveillance
