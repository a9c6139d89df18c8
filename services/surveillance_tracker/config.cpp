#include "services/surveillance_tracker/config.hpp"

#include <set>
#include <string>

#include "common/core/error.hpp"
#include "common/estimation/homography.hpp"

namespace argus::surveillance {

SurveillanceParams params_of(const config::SurveillanceTrackerConfig& cfg) {
  SurveillanceParams p;
  const auto& d = cfg.detector();
  p.detector.differencing.lowpass_sigma_px = d.lowpass_sigma_px();
  p.detector.differencing.threshold = d.threshold();
  p.detector.differencing.open_px = static_cast<int>(d.open_px());
  p.detector.differencing.close_px = static_cast<int>(d.close_px());
  p.detector.differencing.min_area_px = static_cast<int>(d.min_area_px());
  p.detector.downscale = static_cast<int>(d.downscale());
  p.detector.frame_differencing = d.frame_differencing();
  p.detector.frame_difference_lag = static_cast<int>(d.frame_difference_lag());
  p.detector.background = d.background();
  p.detector.background_threshold = d.background_threshold();
  p.detector.background_learning_rate = d.background_learning_rate();
  p.detector.background_absorb_frames = static_cast<int>(d.background_absorb_frames());
  p.detector.ghost_edge_ratio = d.ghost_edge_ratio();
  p.detector.gain_compensation = d.gain_compensation();
  p.detector.shadow_ratio_min = d.shadow_ratio_min();
  p.detector.shadow_ratio_max = d.shadow_ratio_max();
  p.detector.group_gap_frac = d.group_gap_frac();
  p.detector.group_max_width_over_height = d.group_max_width_over_height();
  p.detector.max_blobs = static_cast<int>(d.max_blobs());

  const auto& t = cfg.tracker();
  // The filters' own gates stay open (+inf, the core's default): gating is on the assignment.
  p.tracker.image_filter.alpha = t.image_alpha();
  p.tracker.image_filter.beta = t.image_beta();
  p.tracker.ground_filter.alpha = t.ground_alpha();
  p.tracker.ground_filter.beta = t.ground_beta();
  p.tracker.gate_px = t.gate_px();
  p.tracker.confirm_hits = static_cast<int>(t.confirm_hits());
  p.tracker.tentative_max_misses = static_cast<int>(t.tentative_max_misses());
  p.tracker.lost_after_misses = static_cast<int>(t.lost_after_misses());
  p.tracker.delete_after_misses = static_cast<int>(t.delete_after_misses());
  p.tracker.suppress_fragment_births = t.suppress_fragment_births();
  p.tracker.fragment_margin_px = t.fragment_margin_px();
  p.tracker.max_stamp_gap_s = t.max_stamp_gap_s();
  p.tracker.merge_inside_fraction = t.merge_inside_fraction();
  p.tracker.group_area_ratio = t.group_area_ratio();
  p.tracker.group_velocity_decay = t.group_velocity_decay();
  p.tracker.confirm_motion_hits = static_cast<int>(t.confirm_motion_hits());
  p.tracker.motion_min_fraction = t.motion_min_fraction();
  p.tracker.appearance_weight = t.appearance_weight();
  p.tracker.keep_still_frames = static_cast<int>(t.keep_still_frames());

  for (const auto& g : cfg.ground_points()) {
    p.ground.image_points_px.emplace_back(g.image_x_px(), g.image_y_px());
    p.ground.ground_points_m.emplace_back(g.ground_x_m(), g.ground_y_m());
  }
  for (const auto& a : cfg.critical_areas()) {
    CriticalArea area;
    area.id = a.id();
    area.name = a.name();
    for (const auto& v : a.vertex()) area.polygon_m.emplace_back(v.x_m(), v.y_m());
    p.zones.areas.push_back(std::move(area));
  }
  p.zones.inertia_frames = static_cast<int>(cfg.zone_inertia_frames());
  return p;
}

void check_config(const config::SurveillanceTrackerConfig& cfg, const config::LoadedConfig& loaded) {
  const auto odd_or_zero = [](uint32_t px) { return px == 0 || px % 2 == 1; };
  const auto& d = cfg.detector();
  loaded.check(odd_or_zero(d.open_px()), "detector.open_px", "must be 0 or odd");
  loaded.check(odd_or_zero(d.close_px()), "detector.close_px", "must be 0 or odd");
  loaded.check(d.downscale() != 3, "detector.downscale", "must be 1, 2 or 4");
  loaded.check(d.frame_differencing() || d.background(), "detector.frame_differencing",
               "frame_differencing or background (or both) must be on");
  const auto& t = cfg.tracker();
  loaded.check(t.delete_after_misses() >= t.lost_after_misses(), "tracker.delete_after_misses",
               "must be >= tracker.lost_after_misses (" + std::to_string(t.lost_after_misses()) + ")");
  loaded.check(t.image_beta() < 4.0 - 2.0 * t.image_alpha(), "tracker.image_beta",
               "must be < 4 - 2 image_alpha (the α-β filter is unstable otherwise)");
  loaded.check(t.ground_beta() < 4.0 - 2.0 * t.ground_alpha(), "tracker.ground_beta",
               "must be < 4 - 2 ground_alpha (the α-β filter is unstable otherwise)");

  loaded.check(!cfg.image_topic().empty(), "image_topic", "must not be empty");
  loaded.check(!cfg.tracks_topic().empty(), "tracks_topic", "must not be empty");
  loaded.check(!cfg.zone_event_topic().empty(), "zone_event_topic", "must not be empty");
  loaded.check(cfg.tracks_topic() != cfg.zone_event_topic(), "zone_event_topic", "must differ from tracks_topic");
  loaded.check(cfg.tracks_topic() != cfg.image_topic(), "tracks_topic", "must differ from image_topic");
  loaded.check(cfg.ground_frame_id().size() <= 64, "ground_frame_id", "at most 64 characters (the IDL bound)");

  const int pairs = cfg.ground_points_size();
  loaded.check(pairs == 0 || pairs >= 4, "ground_points",
               "needs at least 4 image <-> ground pairs (or none: no ground plane), has " + std::to_string(pairs));
  if (pairs >= 4) {
    const SurveillanceParams p = params_of(cfg);
    const auto fit = estimation::fit_ground_plane_map(p.ground.image_points_px, p.ground.ground_points_m);
    loaded.check(fit.status == estimation::Status::kOk, "ground_points",
                 "give no homography (are three of them on one line, or two the same?)");
  }
  std::set<uint32_t> ids;
  for (int i = 0; i < cfg.critical_areas_size(); ++i) {
    const auto& a = cfg.critical_areas(i);
    const std::string where = "critical_areas[" + std::to_string(i) + "]";
    loaded.check(pairs >= 4, where, "a critical area needs a ground plane: set ground_points");
    loaded.check(ids.insert(a.id()).second, where + ".id", "id " + std::to_string(a.id()) + " is used by another area");
    loaded.check(a.vertex_size() >= 3, where + ".vertex", "needs at least 3 vertices");
    loaded.check(a.name().size() <= 64, where + ".name", "at most 64 characters (the IDL bound)");
  }
  // Whatever the core refuses that the checks above let through, named as the core names it.
  try {
    validate(params_of(cfg));
  } catch (const Error& e) {
    loaded.check(false, "surveillance params", e.what());
  }
}

}  // namespace argus::surveillance
