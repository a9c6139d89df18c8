#include "services/surveillance_tracker/wire.hpp"

#include "common/convert/geometry.hpp"

namespace argus::surveillance {
namespace {

msg::Point2 point(const Eigen::Vector2d& v) { return convert::to_msg(v); }

msg::TrackState to_msg(TrackState s) {
  switch (s) {
    case TrackState::kTentative: return msg::TRACK_TENTATIVE;
    case TrackState::kConfirmed: return msg::TRACK_CONFIRMED;
    case TrackState::kLost: return msg::TRACK_LOST;
  }
  return msg::TRACK_LOST;
}

Eigen::Vector2d vec(const msg::Point2& p) { return convert::from_msg(p); }

TrackState from_msg(msg::TrackState s) {
  switch (s) {
    case msg::TRACK_TENTATIVE: return TrackState::kTentative;
    case msg::TRACK_CONFIRMED: return TrackState::kConfirmed;
    case msg::TRACK_LOST: return TrackState::kLost;
  }
  return TrackState::kLost;
}

}  // namespace

void to_msg(const FrameResult& r, msg::TrackList& out) {
  out.frame_index(r.frame_index);
  out.blobs(static_cast<uint32_t>(r.blobs.size()));
  uint32_t tentative = 0, confirmed = 0, lost = 0;
  auto& tracks = out.tracks();
  tracks.clear();
  for (const Track& t : r.tracks) {
    switch (t.state) {
      case TrackState::kTentative: ++tentative; break;
      case TrackState::kConfirmed: ++confirmed; break;
      case TrackState::kLost: ++lost; break;
    }
    if (tracks.size() >= msg::TRACKS_MAX) continue;  // the IDL bound; counted below
    msg::Track m;
    m.id(t.id);
    m.state(to_msg(t.state));
    m.box_px().x_px(t.box_px.x);
    m.box_px().y_px(t.box_px.y);
    m.box_px().width_px(t.box_px.width);
    m.box_px().height_px(t.box_px.height);
    m.centroid_px(point(t.centroid_px));
    m.bottom_px(point(t.bottom_px));
    m.velocity_px_per_s(point(t.velocity_px_per_s));
    m.has_ground(t.has_ground);
    m.ground_m(point(t.ground_m));
    m.ground_velocity_mps(point(t.ground_velocity_mps));
    m.hits(t.hits);
    m.misses(t.misses);
    m.age_frames(t.age_frames);
    tracks.push_back(m);
  }
  out.tentative(tentative);
  out.confirmed(confirmed);
  out.lost(lost);
  out.tracks_dropped(static_cast<uint32_t>(r.tracks.size() - tracks.size()));
  out.zone_events(static_cast<uint32_t>(r.events.size()));
}

void to_msg(const ZoneEvent& e, const std::string& area_name, msg::ZoneEvent& out) {
  out.kind(e.kind == ZoneEvent::Kind::kIntrusion ? msg::ZONE_INTRUSION : msg::ZONE_EXIT);
  out.area_id(e.area_id);
  out.area_name(area_name.substr(0, msg::AREA_NAME_MAX));
  out.track_id(e.track_id);
  out.track_deleted(e.track_deleted);
  out.ground_m(point(e.ground_m));
  out.ground_velocity_mps(point(e.ground_velocity_mps));
}

Track from_msg(const msg::Track& m) {
  Track t;
  t.id = m.id();
  t.state = from_msg(m.state());
  t.box_px = cv::Rect2d(m.box_px().x_px(), m.box_px().y_px(), m.box_px().width_px(), m.box_px().height_px());
  t.centroid_px = vec(m.centroid_px());
  t.bottom_px = vec(m.bottom_px());
  t.velocity_px_per_s = vec(m.velocity_px_per_s());
  t.has_ground = m.has_ground();
  t.ground_m = vec(m.ground_m());
  t.ground_velocity_mps = vec(m.ground_velocity_mps());
  t.hits = m.hits();
  t.misses = m.misses();
  t.age_frames = m.age_frames();
  return t;
}

ZoneEvent from_msg(const msg::ZoneEvent& m) {
  ZoneEvent e;
  e.kind = m.kind() == msg::ZONE_INTRUSION ? ZoneEvent::Kind::kIntrusion : ZoneEvent::Kind::kExit;
  e.area_id = m.area_id();
  e.track_id = m.track_id();
  e.stamp_ns = m.header().stamp_ns();
  e.track_deleted = m.track_deleted();
  e.ground_m = vec(m.ground_m());
  e.ground_velocity_mps = vec(m.ground_velocity_mps());
  return e;
}

}  // namespace argus::surveillance
