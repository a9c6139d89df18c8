// argus-surveillance's config mapping and message conversion: the proto defaults are the core's
// defaults, every field reaches the core, consistency errors name file, line and field, and
// the core's results cross to the wire unchanged.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/core/error.hpp"
#include "services/surveillance_tracker/node.hpp"

namespace argus::surveillance {
namespace {

TEST(SurveillanceConfig, ProtoDefaultsAreTheCoreDefaults) {
  const config::SurveillanceTrackerConfig cfg;
  const SurveillanceParams p = params_of(cfg), p0;
  const auto &d = p.detector, &d0 = p0.detector;
  EXPECT_EQ(d.differencing.lowpass_sigma_px, d0.differencing.lowpass_sigma_px);
  EXPECT_EQ(d.differencing.threshold, d0.differencing.threshold);
  EXPECT_EQ(d.differencing.open_px, d0.differencing.open_px);
  EXPECT_EQ(d.differencing.close_px, d0.differencing.close_px);
  EXPECT_EQ(d.differencing.min_area_px, d0.differencing.min_area_px);
  EXPECT_EQ(d.downscale, d0.downscale);
  EXPECT_EQ(d.frame_differencing, d0.frame_differencing);
  EXPECT_EQ(d.frame_difference_lag, d0.frame_difference_lag);
  EXPECT_EQ(d.background, d0.background);
  EXPECT_EQ(d.background_threshold, d0.background_threshold);
  EXPECT_EQ(d.background_learning_rate, d0.background_learning_rate);
  EXPECT_EQ(d.background_absorb_frames, d0.background_absorb_frames);
  EXPECT_EQ(d.ghost_edge_ratio, d0.ghost_edge_ratio);
  EXPECT_EQ(d.gain_compensation, d0.gain_compensation);
  EXPECT_EQ(d.shadow_ratio_min, d0.shadow_ratio_min);
  EXPECT_EQ(d.shadow_ratio_max, d0.shadow_ratio_max);
  EXPECT_EQ(d.group_gap_frac, d0.group_gap_frac);
  EXPECT_EQ(d.group_max_width_over_height, d0.group_max_width_over_height);
  EXPECT_EQ(d.max_blobs, d0.max_blobs);
  const auto &t = p.tracker, &t0 = p0.tracker;
  EXPECT_EQ(t.image_filter.alpha, t0.image_filter.alpha);
  EXPECT_EQ(t.image_filter.beta, t0.image_filter.beta);
  EXPECT_EQ(t.image_filter.gate_radius, t0.image_filter.gate_radius);
  EXPECT_EQ(t.ground_filter.alpha, t0.ground_filter.alpha);
  EXPECT_EQ(t.ground_filter.beta, t0.ground_filter.beta);
  EXPECT_EQ(t.ground_filter.gate_radius, t0.ground_filter.gate_radius);
  EXPECT_EQ(t.gate_px, t0.gate_px);
  EXPECT_EQ(t.confirm_hits, t0.confirm_hits);
  EXPECT_EQ(t.tentative_max_misses, t0.tentative_max_misses);
  EXPECT_EQ(t.lost_after_misses, t0.lost_after_misses);
  EXPECT_EQ(t.delete_after_misses, t0.delete_after_misses);
  EXPECT_EQ(t.suppress_fragment_births, t0.suppress_fragment_births);
  EXPECT_EQ(t.fragment_margin_px, t0.fragment_margin_px);
  EXPECT_EQ(t.max_stamp_gap_s, t0.max_stamp_gap_s);
  EXPECT_EQ(t.merge_inside_fraction, t0.merge_inside_fraction);
  EXPECT_EQ(t.group_area_ratio, t0.group_area_ratio);
  EXPECT_EQ(t.group_velocity_decay, t0.group_velocity_decay);
  EXPECT_EQ(t.confirm_motion_hits, t0.confirm_motion_hits);
  EXPECT_EQ(t.motion_min_fraction, t0.motion_min_fraction);
  EXPECT_EQ(t.appearance_weight, t0.appearance_weight);
  EXPECT_EQ(t.keep_still_frames, t0.keep_still_frames);
  EXPECT_TRUE(p.ground.image_points_px.empty());
  EXPECT_TRUE(p.ground.ground_points_m.empty());
  EXPECT_TRUE(p.zones.areas.empty());
  EXPECT_EQ(p.zones.inertia_frames, p0.zones.inertia_frames);
  EXPECT_NO_THROW(validate(p));
}

TEST(SurveillanceConfig, GroundPairsAndAreasReachTheCore) {
  config::SurveillanceTrackerConfig cfg;
  const double px[4][2] = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  for (const auto& q : px) {
    auto* g = cfg.add_ground_points();
    g->set_image_x_px(q[0]);
    g->set_image_y_px(q[1]);
    g->set_ground_x_m(q[0] / 10);
    g->set_ground_y_m(q[1] / 10);
  }
  auto* a = cfg.add_critical_areas();
  a->set_id(7);
  a->set_name("gate");
  for (const auto& q : px) {
    auto* v = a->add_vertex();
    v->set_x_m(q[0] / 20);
    v->set_y_m(q[1] / 20);
  }
  cfg.set_zone_inertia_frames(3);
  const SurveillanceParams p = params_of(cfg);
  ASSERT_EQ(p.ground.image_points_px.size(), 4u);
  EXPECT_EQ(p.ground.ground_points_m[2], Eigen::Vector2d(10, 10));
  ASSERT_EQ(p.zones.areas.size(), 1u);
  EXPECT_EQ(p.zones.areas[0].id, 7u);
  EXPECT_EQ(p.zones.areas[0].name, "gate");
  EXPECT_EQ(p.zones.areas[0].polygon_m[1], Eigen::Vector2d(5, 0));
  EXPECT_EQ(p.zones.inertia_frames, 3);
  const SurveillanceTracker tracker(p);
  ASSERT_NE(tracker.ground_map(), nullptr);
  EXPECT_LT(tracker.ground_fit_rms_m(), 1e-9);
}

std::string check_error(const std::string& text) {
  const std::string path = testing::TempDir() + "surveillance_config_test.pbtxt";
  std::ofstream(path) << text;
  config::SurveillanceTrackerConfig cfg;
  config::LoadedConfig loaded;
  try {
    config::load(path, {}, &cfg, &loaded);
    check_config(cfg, loaded);
  } catch (const Error& e) {
    std::filesystem::remove(path);
    return e.what();
  }
  std::filesystem::remove(path);
  return "";
}

TEST(SurveillanceConfig, ConsistencyErrorsNameFileLineAndField) {
  EXPECT_EQ(check_error("name: \"s\"\n"), "");
  std::string e = check_error("name: \"s\"\ntracker {\n  lost_after_misses: 9\n  delete_after_misses: 4\n}\n");
  EXPECT_NE(e.find("surveillance_config_test.pbtxt:4"), std::string::npos) << e;
  EXPECT_NE(e.find("tracker.delete_after_misses"), std::string::npos) << e;
  e = check_error("detector { open_px: 4 }\n");
  EXPECT_NE(e.find("detector.open_px"), std::string::npos) << e;
  e = check_error("ground_points { image_x_px: 1 }\nground_points { image_x_px: 2 }\n");
  EXPECT_NE(e.find("ground_points"), std::string::npos) << e;
  EXPECT_NE(e.find("at least 4"), std::string::npos) << e;
  // Four pairs on one line give no homography.
  e = check_error(
      "ground_points { image_x_px: 0 ground_x_m: 0 }\nground_points { image_x_px: 1 ground_x_m: 1 }\n"
      "ground_points { image_x_px: 2 ground_x_m: 2 }\nground_points { image_x_px: 3 ground_x_m: 3 }\n");
  EXPECT_NE(e.find("no homography"), std::string::npos) << e;
  e = check_error("critical_areas { id: 1 vertex { x_m: 0 } }\n");
  EXPECT_NE(e.find("critical_areas[0]"), std::string::npos) << e;
  e = check_error("tracks_topic: \"a\"\nzone_event_topic: \"a\"\n");
  EXPECT_NE(e.find("zone_event_topic"), std::string::npos) << e;
}

TEST(SurveillanceWire, TrackListCarriesTheCoreTracksAndCounts) {
  FrameResult r;
  r.frame_index = 12;
  r.blobs.resize(3);
  Track t;
  t.id = 5;
  t.state = TrackState::kConfirmed;
  t.box_px = cv::Rect2d(10, 20, 30, 40);
  t.centroid_px = {25, 40};
  t.bottom_px = {25, 60};
  t.velocity_px_per_s = {1.5, -2};
  t.has_ground = true;
  t.ground_m = {3, 4};
  t.ground_velocity_mps = {0.5, 0.25};
  t.hits = 9;
  t.misses = 1;
  t.age_frames = 11;
  r.tracks.push_back(t);
  t.id = 6;
  t.state = TrackState::kTentative;
  r.tracks.push_back(t);
  msg::TrackList m;
  to_msg(r, m);
  EXPECT_EQ(m.frame_index(), 12u);
  EXPECT_EQ(m.blobs(), 3u);
  EXPECT_EQ(m.confirmed(), 1u);
  EXPECT_EQ(m.tentative(), 1u);
  EXPECT_EQ(m.lost(), 0u);
  EXPECT_EQ(m.tracks_dropped(), 0u);
  ASSERT_EQ(m.tracks().size(), 2u);
  const msg::Track& w = m.tracks()[0];
  EXPECT_EQ(w.id(), 5u);
  EXPECT_EQ(w.state(), msg::TRACK_CONFIRMED);
  EXPECT_EQ(w.box_px().width_px(), 30);
  EXPECT_EQ(w.bottom_px().y(), 60);
  EXPECT_EQ(w.velocity_px_per_s().x(), 1.5);
  EXPECT_TRUE(w.has_ground());
  EXPECT_EQ(w.ground_m().y(), 4);
  EXPECT_EQ(w.ground_velocity_mps().x(), 0.5);
  EXPECT_EQ(w.hits(), 9u);
  EXPECT_EQ(w.misses(), 1u);
  EXPECT_EQ(w.age_frames(), 11u);
  EXPECT_EQ(m.tracks()[1].state(), msg::TRACK_TENTATIVE);
}

TEST(SurveillanceWire, MoreTracksThanTheBoundAreCounted) {
  FrameResult r;
  r.tracks.resize(msg::TRACKS_MAX + 10);
  msg::TrackList m;
  to_msg(r, m);
  EXPECT_EQ(m.tracks().size(), msg::TRACKS_MAX);
  EXPECT_EQ(m.tracks_dropped(), 10u);
  EXPECT_EQ(m.tentative(), msg::TRACKS_MAX + 10);
}

TEST(SurveillanceWire, ZoneEventsKeepKindAreaAndTrack) {
  ZoneEvent e;
  e.kind = ZoneEvent::Kind::kExit;
  e.area_id = 2;
  e.track_id = 17;
  e.track_deleted = true;
  e.ground_m = {1, 2};
  e.ground_velocity_mps = {0.1, 0.2};
  msg::ZoneEvent m;
  to_msg(e, "doorway", m);
  EXPECT_EQ(m.kind(), msg::ZONE_EXIT);
  EXPECT_EQ(m.area_id(), 2u);
  EXPECT_EQ(m.area_name().to_string(), "doorway");
  EXPECT_EQ(m.track_id(), 17u);
  EXPECT_TRUE(m.track_deleted());
  EXPECT_EQ(m.ground_m().x(), 1);
  EXPECT_EQ(m.ground_velocity_mps().y(), 0.2);
}

TEST(SurveillanceWire, FromMsgGivesBackWhatToMsgWrote) {
  FrameResult r;
  Track t;
  t.id = 5;
  t.state = TrackState::kLost;
  t.box_px = cv::Rect2d(10.5, 20, 30, 40.25);
  t.centroid_px = {25, 40};
  t.bottom_px = {25, 60};
  t.velocity_px_per_s = {1.5, -2};
  t.has_ground = true;
  t.ground_m = {3, 4};
  t.ground_velocity_mps = {0.5, 0.25};
  t.hits = 9;
  t.misses = 1;
  t.age_frames = 11;
  r.tracks.push_back(t);
  msg::TrackList m;
  to_msg(r, m);
  const Track back = from_msg(m.tracks()[0]);
  EXPECT_EQ(back.id, t.id);
  EXPECT_EQ(back.state, t.state);
  EXPECT_EQ(back.box_px, t.box_px);
  EXPECT_EQ(back.centroid_px, t.centroid_px);
  EXPECT_EQ(back.bottom_px, t.bottom_px);
  EXPECT_EQ(back.velocity_px_per_s, t.velocity_px_per_s);
  EXPECT_EQ(back.has_ground, t.has_ground);
  EXPECT_EQ(back.ground_m, t.ground_m);
  EXPECT_EQ(back.ground_velocity_mps, t.ground_velocity_mps);
  EXPECT_EQ(back.hits, t.hits);
  EXPECT_EQ(back.misses, t.misses);
  EXPECT_EQ(back.age_frames, t.age_frames);
  EXPECT_EQ(back.blob_index, -1);

  ZoneEvent e;
  e.kind = ZoneEvent::Kind::kIntrusion;
  e.area_id = 2;
  e.track_id = 17;
  e.ground_m = {1, 2};
  e.ground_velocity_mps = {0.1, 0.2};
  msg::ZoneEvent em;
  to_msg(e, "doorway", em);
  em.header().stamp_ns(123);
  const ZoneEvent eb = from_msg(em);
  EXPECT_EQ(eb.kind, e.kind);
  EXPECT_EQ(eb.area_id, e.area_id);
  EXPECT_EQ(eb.track_id, e.track_id);
  EXPECT_FALSE(eb.track_deleted);
  EXPECT_EQ(eb.stamp_ns, 123);
  EXPECT_EQ(eb.ground_m, e.ground_m);
  EXPECT_EQ(eb.ground_velocity_mps, e.ground_velocity_mps);
}

}  // namespace
}  // namespace argus::surveillance
