// Scored test on the synthetic plaza (issue 7): the fixed wide camera of `synthetic:plaza_wide`
// (camera_source's FixedWorldSource over common/world) watches three scripted walkers on
// well-separated lanes; the true people come with every frame. The homography is computed as
// a user would from config: known ground points and where they appear in the image (here
// projected with the camera model instead of clicked). Targets: MOTA >= 0.9, no id switch,
// intrusion raised within 3 frames of the true entry into the critical area.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "common/world/renderer.hpp"
#include "services/camera_source/core/world_view.hpp"
#include "services/camera_source/sources/world_source.hpp"
#include "services/surveillance_tracker/core/mot_metrics.hpp"
#include "services/surveillance_tracker/core/surveillance.hpp"

namespace argus::surveillance {
namespace {

constexpr double kRateHz = 30.0;
constexpr int kFrames = 600;         // 20 s
constexpr int kWarmupFrames = 45;    // background_stable_frames + confirm_hits, rounded up
constexpr double kMatchRadiusM = 1.0;
constexpr uint32_t kZoneId = 1;
constexpr uint64_t kZoneWalker = 12;  // the one walker whose lane crosses the zone

void add_walker(config::WorldConfig::Plaza* plaza, uint32_t id, double y_m, double x0_m, double x1_m,
                double speed_mps) {
  auto* p = plaza->add_person();
  p->set_id(id);
  auto* a = p->add_waypoint();
  a->set_x_m(x0_m);
  a->set_y_m(y_m);
  auto* b = p->add_waypoint();
  b->set_x_m(x1_m);
  b->set_y_m(y_m);
  p->set_speed_mps(speed_mps);
  p->set_loop(false);  // back and forth on its lane
}

// The plaza_wide camera of camera_source's node defaults: over the south wall at 8 m,
// looking north, 25 degrees down, 640x480, 60 degrees horizontal field of view.
camera::WorldViewParams plaza_view() {
  camera::WorldViewParams v;
  v.world.set_scene(config::WorldConfig::PLAZA);
  auto* plaza = v.world.mutable_plaza();
  plaza->set_random_people(0);
  // Lanes 10 m apart in depth: in the image a nearer walker's head stays below a farther
  // walker's feet, so the walkers are well separated in the image too.
  add_walker(plaza, 11, -8.0, -6.0, 6.0, 1.1);
  add_walker(plaza, kZoneWalker, 2.0, -4.0, 9.0, 1.3);
  add_walker(plaza, 13, 12.0, 12.0, -12.0, 1.0);
  v.width_px = 640;
  v.height_px = 480;
  v.hfov_rad = 60.0 * M_PI / 180.0;
  v.T_ref_camera = world::camera_pose({0, -22, 8}, M_PI / 2, 25.0 * M_PI / 180.0);
  return v;
}

std::optional<Eigen::Vector2d> project(const camera::WorldView& view, const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d c = view.T_world_camera(Eigen::Isometry3d::Identity()).inverse() * p_world;
  if (c.z() <= 0.1) return std::nullopt;
  const auto& k = view.camera();
  return Eigen::Vector2d(k.fx_px * c.x() / c.z() + k.cx_px, k.fy_px * c.y() / c.z() + k.cy_px);
}

const std::vector<Eigen::Vector2d> kZone{{2, 0.5}, {5, 0.5}, {5, 3.5}, {2, 3.5}};

SurveillanceParams plaza_params(const camera::WorldView& view) {
  SurveillanceParams p;  // defaults, except what a 30 Hz camera asks for
  // At 30 Hz a walker 34 m away moves about 0.3 px a frame at the working resolution: too
  // little for frame-to-frame differencing to see, and its pixels would look still and be
  // taken as background. Differencing against the frame 0.2 s back sees it move.
  p.detector.frame_difference_lag = 6;
  // Ground points a user would survey: a grid on the plaza floor.
  for (const double x : {-6.0, 0.0, 6.0}) {
    for (const double y : {-8.0, 0.0, 10.0}) {
      const auto px = project(view, {x, y, 0});
      if (!px) continue;
      p.ground.image_points_px.push_back(*px);
      p.ground.ground_points_m.emplace_back(x, y);
    }
  }
  p.zones.areas.push_back({kZoneId, "gate", kZone});
  p.zones.inertia_frames = 2;
  return p;
}

// A person counts as truth when its feet are in the image and a ray from the camera to its
// body (0.3 m above the feet) hits it first.
bool visible(const camera::WorldView& view, const camera::PersonState& person, double t_s) {
  const Eigen::Vector3d feet(person.x_m, person.y_m, 0.0);
  const auto px = project(view, feet);
  if (!px || px->x() < 2 || px->y() < 2 || px->x() > view.camera().width_px - 3 ||
      px->y() > view.camera().height_px - 3) {
    return false;
  }
  const Eigen::Vector3d eye = view.T_world_camera(Eigen::Isometry3d::Identity()).translation();
  world::RayHit hit;
  const Eigen::Vector3d target = feet + Eigen::Vector3d(0, 0, 0.3);
  // Start 2 m in front of the camera: the plaza_wide camera sits in the facade of a building
  // on the south side (the renderer sees out of it; a ray from inside would hit it at 0).
  const Eigen::Vector3d dir = (target - eye).normalized();
  if (view.world().ray_cast(eye + 2.0 * dir, dir, 1e3, t_s, hit) != world::Status::kOk) return false;
  return hit.hit && hit.kind == world::Kind::kPerson && hit.id == person.id;
}

TEST(PlazaScenario, MotaIdSwitchesAndIntrusionLatency) {
  const camera::WorldViewParams vp = plaza_view();
  const camera::WorldView view(vp);  // camera model and ray casts for the truth
  camera::FixedWorldSource source(vp, kRateHz, "plaza_wide");
  SurveillanceTracker tracker(plaza_params(view));
  ASSERT_NE(tracker.ground_map(), nullptr);
  EXPECT_LT(tracker.ground_fit_rms_m(), 1e-6);

  MotAccumulator mot(kMatchRadiusM);
  cv::Mat frame;
  std::vector<camera::PersonState> people;
  std::vector<MotObject> truths, hypotheses;
  bool was_inside = false;
  std::vector<int> true_entries, intrusions;  // frame numbers
  for (int k = 0; k < kFrames; ++k) {
    ASSERT_EQ(source.read(frame), camera::ReadResult::kFrame);
    ASSERT_TRUE(source.people_of_last_frame(people));
    const auto stamp_ns = static_cast<int64_t>(std::llround(source.last_time_s() * 1e9));
    const FrameResult& r = tracker.step(frame, stamp_ns);
    ASSERT_TRUE(r.frame_ok);
    for (const auto& e : r.events) {
      if (e.kind == ZoneEvent::Kind::kIntrusion && e.area_id == kZoneId) intrusions.push_back(k);
    }
    truths.clear();
    hypotheses.clear();
    for (const auto& person : people) {
      const Eigen::Vector2d g(person.x_m, person.y_m);
      if (person.id == kZoneWalker) {
        const bool inside = point_in_polygon(g, kZone);
        if (inside && !was_inside) true_entries.push_back(k);
        was_inside = inside;
      }
      if (visible(view, person, source.last_time_s())) truths.push_back({person.id, g});
    }
    for (const auto& t : r.tracks) {
      if (t.state == TrackState::kConfirmed && t.has_ground) hypotheses.push_back({t.id, t.ground_m});
    }
    if (k >= kWarmupFrames) mot.add_frame(truths, hypotheses);
  }
  const MotSummary s = mot.summary();
  std::printf("plaza: %llu frames, %llu truths, MOTA %.4f, MOTP %.3f m, precision %.4f, recall %.4f, "
              "misses %llu, false positives %llu, id switches %llu, tracks created %llu\n",
              static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.truths), s.mota,
              s.motp, s.precision, s.recall, static_cast<unsigned long long>(s.misses),
              static_cast<unsigned long long>(s.false_positives), static_cast<unsigned long long>(s.id_switches),
              static_cast<unsigned long long>(tracker.counters().tracks_created));
  EXPECT_GT(s.truths, static_cast<uint64_t>(2.5 * (kFrames - kWarmupFrames)));  // all three mostly visible
  EXPECT_GE(s.mota, 0.9);
  EXPECT_EQ(s.id_switches, 0u);

  ASSERT_GE(true_entries.size(), 2u);
  ASSERT_EQ(intrusions.size(), true_entries.size());
  for (std::size_t i = 0; i < true_entries.size(); ++i) {
    const int latency = intrusions[i] - true_entries[i];
    std::printf("plaza: zone entry %zu at frame %d, intrusion at frame %d (latency %d frames)\n", i, true_entries[i],
                intrusions[i], latency);
    EXPECT_GE(latency, -3);
    EXPECT_LE(latency, 3);
  }
}

TEST(PlazaScenario, SameFramesGiveIdenticalResults) {
  const camera::WorldViewParams vp = plaza_view();
  const camera::WorldView view(vp);
  camera::FixedWorldSource source(vp, kRateHz, "plaza_wide");
  SurveillanceTracker a(plaza_params(view)), b(plaza_params(view));
  cv::Mat frame;
  for (int k = 0; k < 120; ++k) {
    ASSERT_EQ(source.read(frame), camera::ReadResult::kFrame);
    const int64_t stamp = static_cast<int64_t>(k) * 33'333'333;
    const FrameResult& ra = a.step(frame, stamp);
    const FrameResult& rb = b.step(frame.clone(), stamp);
    ASSERT_EQ(ra.blobs.size(), rb.blobs.size());
    ASSERT_EQ(ra.tracks.size(), rb.tracks.size());
    for (std::size_t i = 0; i < ra.tracks.size(); ++i) {
      EXPECT_EQ(ra.tracks[i].id, rb.tracks[i].id);
      EXPECT_EQ(ra.tracks[i].state, rb.tracks[i].state);
      EXPECT_EQ(ra.tracks[i].centroid_px, rb.tracks[i].centroid_px);
      EXPECT_EQ(ra.tracks[i].ground_m, rb.tracks[i].ground_m);
      EXPECT_EQ(ra.tracks[i].ground_velocity_mps, rb.tracks[i].ground_velocity_mps);
    }
    ASSERT_EQ(ra.events.size(), rb.events.size());
  }
}

}  // namespace
}  // namespace argus::surveillance
