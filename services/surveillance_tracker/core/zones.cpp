#include "services/surveillance_tracker/core/zones.hpp"

#include <algorithm>

namespace argus::surveillance {

bool point_in_polygon(const Eigen::Vector2d& p, std::span<const Eigen::Vector2d> polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    // Edge (b, a) straddles the horizontal line through p, and crosses it right of p.
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = b.x() + (p.y() - b.y()) * (a.x() - b.x()) / (a.y() - b.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

ZoneMonitor::ZoneMonitor(const ZoneParams& params) : params_(params) {
  validate(params_);
}

ZoneMonitor::Entry& ZoneMonitor::entry(uint64_t track_id, std::size_t area) {
  for (Entry& e : entries_) {
    if (e.track_id == track_id && e.area == area) return e;
  }
  Entry e;
  e.track_id = track_id;
  e.area = area;
  entries_.push_back(e);
  return entries_.back();
}

bool ZoneMonitor::inside(uint64_t track_id, uint32_t area_id) const {
  for (const Entry& e : entries_) {
    if (e.track_id == track_id && params_.areas[e.area].id == area_id) return e.inside;
  }
  return false;
}

void ZoneMonitor::update(std::span<const Track> tracks, int64_t stamp_ns, std::vector<ZoneEvent>& events) {
  if (params_.areas.empty()) return;
  for (Entry& e : entries_) e.seen = false;
  const int k = params_.inertia_frames;
  for (const Track& t : tracks) {
    for (std::size_t a = 0; a < params_.areas.size(); ++a) {
      Entry& e = entry(t.id, a);
      e.seen = true;
      if (t.state != TrackState::kConfirmed || !t.has_ground) continue;
      e.last_ground_m = t.ground_m;
      e.last_velocity_mps = t.ground_velocity_mps;
      if (point_in_polygon(t.ground_m, params_.areas[a].polygon_m)) {
        ++e.inside_run;
        e.outside_run = 0;
      } else {
        ++e.outside_run;
        e.inside_run = 0;
      }
      ZoneEvent ev;
      ev.area_id = params_.areas[a].id;
      ev.track_id = t.id;
      ev.stamp_ns = stamp_ns;
      ev.ground_m = t.ground_m;
      ev.ground_velocity_mps = t.ground_velocity_mps;
      if (!e.inside && e.inside_run >= k) {
        e.inside = true;
        ev.kind = ZoneEvent::Kind::kIntrusion;
        events.push_back(ev);
      } else if (e.inside && e.outside_run >= k) {
        e.inside = false;
        ev.kind = ZoneEvent::Kind::kExit;
        events.push_back(ev);
      }
    }
  }
  // Tracks that ended: an exit for each area they were inside, then forget them.
  for (const Entry& e : entries_) {
    if (e.seen || !e.inside) continue;
    ZoneEvent ev;
    ev.kind = ZoneEvent::Kind::kExit;
    ev.area_id = params_.areas[e.area].id;
    ev.track_id = e.track_id;
    ev.stamp_ns = stamp_ns;
    ev.track_deleted = true;
    ev.ground_m = e.last_ground_m;
    ev.ground_velocity_mps = e.last_velocity_mps;
    events.push_back(ev);
  }
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [](const Entry& e) { return !e.seen; }),
                 entries_.end());
}

}  // namespace argus::surveillance
