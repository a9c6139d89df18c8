#include "services/surveillance_tracker/core/params.hpp"

#include <cmath>
#include <set>
#include <string>

#include "common/core/error.hpp"
#include "services/surveillance_tracker/core/types.hpp"

namespace argus::surveillance {

namespace {

void require(bool ok, const std::string& field, const std::string& rule) {
  if (!ok) throw usage_error("surveillance params: " + field + " " + rule);
}

bool odd_or_zero(int px) { return px == 0 || (px > 0 && px % 2 == 1); }

}  // namespace

const char* to_string(TrackState state) {
  switch (state) {
    case TrackState::kTentative: return "tentative";
    case TrackState::kConfirmed: return "confirmed";
    case TrackState::kLost: return "lost";
  }
  return "unknown";
}

void validate(const DetectorParams& d) {
  require(d.differencing.lowpass_sigma_px >= 0.0 && d.differencing.lowpass_sigma_px <= 20.0,
          "detector.differencing.lowpass_sigma_px", "must be in [0, 20]");
  require(d.differencing.threshold > 0.0 && d.differencing.threshold < 255.0, "detector.differencing.threshold",
          "must be in (0, 255)");
  require(odd_or_zero(d.differencing.open_px) && d.differencing.open_px <= 31, "detector.differencing.open_px",
          "must be 0 or odd, <= 31");
  require(odd_or_zero(d.differencing.close_px) && d.differencing.close_px <= 31, "detector.differencing.close_px",
          "must be 0 or odd, <= 31");
  require(d.differencing.min_area_px >= 1, "detector.differencing.min_area_px", "must be >= 1");
  require(d.downscale == 1 || d.downscale == 2 || d.downscale == 4, "detector.downscale", "must be 1, 2 or 4");
  require(d.frame_difference_lag >= 1 && d.frame_difference_lag <= 30, "detector.frame_difference_lag",
          "must be in [1, 30]");
  require(d.frame_differencing || d.background, "detector",
          "needs frame_differencing or background (or both)");
  require(d.background_threshold > 0.0 && d.background_threshold < 255.0, "detector.background_threshold",
          "must be in (0, 255)");
  require(d.background_learning_rate > 0.0 && d.background_learning_rate <= 1.0,
          "detector.background_learning_rate", "must be in (0, 1]");
  require(d.background_absorb_frames >= 2 && d.background_absorb_frames <= 254,
          "detector.background_absorb_frames", "must be in [2, 254]");
  require(d.ghost_edge_ratio >= 0.0 && d.ghost_edge_ratio <= 10.0, "detector.ghost_edge_ratio", "must be in [0, 10]");
  require(d.shadow_ratio_min >= 0.0 && d.shadow_ratio_min < 1.0, "detector.shadow_ratio_min", "must be in [0, 1)");
  require(d.shadow_ratio_min == 0.0 || (d.shadow_ratio_max > d.shadow_ratio_min && d.shadow_ratio_max < 1.0),
          "detector.shadow_ratio_max", "must be in (shadow_ratio_min, 1)");
  require(d.group_gap_frac >= 0.0 && d.group_gap_frac <= 2.0, "detector.group_gap_frac", "must be in [0, 2]");
  require(d.group_max_width_over_height > 0.0 && d.group_max_width_over_height <= 10.0,
          "detector.group_max_width_over_height", "must be in (0, 10]");
  require(d.max_blobs >= 1 && d.max_blobs <= 4096, "detector.max_blobs", "must be in [1, 4096]");
}

void validate(const TrackerParams& t) {
  require(t.gate_px > 0.0 && std::isfinite(t.gate_px), "tracker.gate_px", "must be finite and > 0");
  require(t.confirm_hits >= 1, "tracker.confirm_hits", "must be >= 1");
  require(t.tentative_max_misses >= 1, "tracker.tentative_max_misses", "must be >= 1");
  require(t.lost_after_misses >= 1, "tracker.lost_after_misses", "must be >= 1");
  require(t.max_stamp_gap_s > 0.0 && std::isfinite(t.max_stamp_gap_s), "tracker.max_stamp_gap_s",
          "must be finite and > 0");
  require(t.delete_after_misses >= t.lost_after_misses, "tracker.delete_after_misses",
          "must be >= tracker.lost_after_misses");
  require(t.fragment_margin_px >= 0.0 && std::isfinite(t.fragment_margin_px), "tracker.fragment_margin_px",
          "must be finite and >= 0");
  require(t.merge_inside_fraction >= 0.0 && t.merge_inside_fraction <= 1.0, "tracker.merge_inside_fraction",
          "must be in [0, 1]");
  require(t.group_area_ratio == 0.0 || (t.group_area_ratio >= 1.0 && t.group_area_ratio <= 100.0),
          "tracker.group_area_ratio", "must be 0 or in [1, 100]");
  require(t.group_velocity_decay >= 0.0 && t.group_velocity_decay <= 1.0, "tracker.group_velocity_decay",
          "must be in [0, 1]");
  require(t.confirm_motion_hits >= 0 && t.confirm_motion_hits <= 1000, "tracker.confirm_motion_hits",
          "must be in [0, 1000]");
  require(t.keep_still_frames >= 1, "tracker.keep_still_frames", "must be >= 1");
  require(t.appearance_weight >= 0.0 && t.appearance_weight <= 10.0, "tracker.appearance_weight", "must be in [0, 10]");
  require(t.motion_min_fraction >= 0.0 && t.motion_min_fraction <= 1.0, "tracker.motion_min_fraction",
          "must be in [0, 1]");
}

void validate(const ZoneParams& z) {
  require(z.inertia_frames >= 1, "zones.inertia_frames", "must be >= 1");
  std::set<uint32_t> ids;
  for (std::size_t i = 0; i < z.areas.size(); ++i) {
    const auto& a = z.areas[i];
    const std::string where = "zones.areas[" + std::to_string(i) + "]";
    require(ids.insert(a.id).second, where + ".id", "is used by another area");
    require(a.polygon_m.size() >= 3, where + ".polygon_m", "needs >= 3 vertices");
    for (const auto& v : a.polygon_m) require(v.allFinite(), where + ".polygon_m", "has a non-finite vertex");
  }
}

void validate(const SurveillanceParams& p) {
  validate(p.detector);
  validate(p.tracker);
  validate(p.zones);
  const auto& g = p.ground;
  require(g.image_points_px.size() == g.ground_points_m.size(), "ground",
          "needs as many image points as ground points");
  require(g.image_points_px.empty() || g.image_points_px.size() >= 4, "ground",
          "needs >= 4 point pairs (or none)");

  for (const auto& v : g.image_points_px) require(v.allFinite(), "ground.image_points_px", "has a non-finite point");
  for (const auto& v : g.ground_points_m) require(v.allFinite(), "ground.ground_points_m", "has a non-finite point");
  require(p.zones.areas.empty() || !g.image_points_px.empty(), "zones.areas", "need a ground plane (ground points)");
}

}  // namespace argus::surveillance
