#include "services/surveillance_tracker/report/tracks_report.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "common/core/format.hpp"
#include "common/core/error.hpp"
#include "common/core/time.hpp"
#include "common/viz/line_plot.hpp"

namespace argus::surveillance::report {
namespace {

using format::fixed;

cv::Point pt(const Eigen::Vector2d& v) {
  return {static_cast<int>(std::lround(v.x())), static_cast<int>(std::lround(v.y()))};
}

// (area, track) pairs inside as of `stamp_ns` by the log's events (intrusion in, exit out).
std::set<std::pair<uint32_t, uint64_t>> occupied_at(const TracksLog& log, int64_t stamp_ns) {
  std::set<std::pair<uint32_t, uint64_t>> inside;
  for (const auto& r : log.events) {
    if (r.event.stamp_ns > stamp_ns) break;  // recorded in frame order
    const auto key = std::make_pair(r.event.area_id, r.event.track_id);
    if (r.event.kind == ZoneEvent::Kind::kIntrusion) inside.insert(key);
    else inside.erase(key);
  }
  return inside;
}

void draw_dashed_rect(cv::Mat& img, const cv::Rect& r, const cv::Scalar& c) {
  constexpr int kDash = 4;
  const auto seg = [&](cv::Point a, cv::Point b) {
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    for (double s = 0; s < len; s += 2 * kDash) {
      const double e = std::min(len, s + kDash);
      const cv::Point p0(a.x + static_cast<int>((b.x - a.x) * s / len), a.y + static_cast<int>((b.y - a.y) * s / len));
      const cv::Point p1(a.x + static_cast<int>((b.x - a.x) * e / len), a.y + static_cast<int>((b.y - a.y) * e / len));
      cv::line(img, p0, p1, c, 1, cv::LINE_AA);
    }
  };
  const cv::Point tl = r.tl(), br = r.br(), tr(br.x, tl.y), bl(tl.x, br.y);
  seg(tl, tr);
  seg(tr, br);
  seg(br, bl);
  seg(bl, tl);
}

// Samples of an area's boundary mapped into the image (edges subdivided: a straight ground
// edge stays straight under a homography, but an edge crossing the horizon must be cut).
std::vector<std::vector<cv::Point>> area_in_image(const CriticalArea& a, const estimation::GroundPlaneMap& map) {
  std::vector<std::vector<cv::Point>> runs(1);
  const size_t n = a.polygon_m.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = a.polygon_m[i], q = a.polygon_m[(i + 1) % n];
    constexpr int kSteps = 16;
    for (int k = 0; k < kSteps; ++k) {
      const auto px = map.ground_to_image(p + (q - p) * (static_cast<double>(k) / kSteps));
      if (!px) {
        if (!runs.back().empty()) runs.emplace_back();
        continue;
      }
      runs.back().push_back(pt(*px));
    }
  }
  std::erase_if(runs, [](const auto& r) { return r.size() < 2; });
  return runs;
}

}  // namespace

TracksSummary summarize(const TracksLog& log, uint32_t long_lived_frames) {
  TracksSummary s;
  s.long_lived_frames = long_lived_frames;
  s.frames = log.frames.size();
  if (!log.frames.empty()) {
    s.duration_s = time::ns_to_s(log.frames.back().stamp_ns - log.frames.front().stamp_ns);
  }
  std::set<uint64_t> ids;
  std::map<uint64_t, TrackSpan> spans;
  for (size_t i = 0; i < log.frames.size(); ++i) {
    const FrameTracks& f = log.frames[i];
    if (i > 0 && f.frame_index != log.frames[i - 1].frame_index + 1) ++s.frames_with_gaps;
    uint64_t confirmed = 0;
    for (const Track& t : f.tracks) {
      ids.insert(t.id);
      if (t.state != TrackState::kConfirmed) continue;
      ++confirmed;
      auto [it, fresh] = spans.try_emplace(t.id);
      TrackSpan& span = it->second;
      if (fresh) {
        span.id = t.id;
        span.first_frame = f.frame_index;
      }
      span.last_frame = f.frame_index;
      ++span.confirmed_frames;
    }
    s.max_confirmed_at_once = std::max(s.max_confirmed_at_once, confirmed);
  }
  s.track_ids = ids.size();
  s.confirmed_ids = spans.size();
  uint64_t confirmed_frames = 0;
  for (const auto& [id, span] : spans) {
    confirmed_frames += span.confirmed_frames;
    if (span.confirmed_frames >= long_lived_frames) ++s.long_lived_ids;
    if (span.last_frame - span.first_frame > s.longest.last_frame - s.longest.first_frame || s.longest.id == 0) {
      s.longest = span;
    }
  }
  if (!spans.empty()) s.mean_confirmed_frames_per_id = static_cast<double>(confirmed_frames) / static_cast<double>(spans.size());
  for (const auto& r : log.events) ++(r.event.kind == ZoneEvent::Kind::kIntrusion ? s.intrusions : s.exits);
  return s;
}

std::string format_summary(const TracksSummary& s, const TracksLog& log) {
  std::ostringstream o;
  o << "frames: " << s.frames << "\n";
  o << "duration_s: " << fixed(s.duration_s, 1) << "\n";
  o << "track_ids: " << s.track_ids << "\n";
  o << "confirmed_ids: " << s.confirmed_ids << "\n";
  o << "long_lived_ids: " << s.long_lived_ids << "   (confirmed in >= " << s.long_lived_frames << " frames)\n";
  o << "mean_confirmed_frames_per_id: " << fixed(s.mean_confirmed_frames_per_id, 1) << "\n";
  o << "max_confirmed_at_once: " << s.max_confirmed_at_once << "\n";
  if (s.longest.id != 0) {
    o << "longest_track: id " << s.longest.id << ", frames " << s.longest.first_frame << "-" << s.longest.last_frame
      << " (" << (s.longest.last_frame - s.longest.first_frame + 1) << " frames)\n";
  }
  if (s.frames_with_gaps > 0) o << "frame_gaps: " << s.frames_with_gaps << "   (frames the tracker did not see)\n";
  o << "intrusions: " << s.intrusions << "\n";
  o << "exits: " << s.exits << "\n";
  const int64_t t0 = log.frames.empty() ? 0 : log.frames.front().stamp_ns;
  constexpr size_t kListed = 30;  // a busy scene has hundreds; all are in the recording
  for (size_t i = 0; i < log.events.size(); ++i) {
    if (i == kListed) {
      o << "  ... " << (log.events.size() - kListed) << " more events (all on the recording's zone event topic)\n";
      break;
    }
    const auto& r = log.events[i];
    const ZoneEvent& e = r.event;
    o << "  t=" << fixed(time::ns_to_s(e.stamp_ns - t0), 2) << " s  "
      << (e.kind == ZoneEvent::Kind::kIntrusion ? "intrusion" : "exit     ") << "  track " << e.track_id << "  area "
      << e.area_id << (r.area_name.empty() ? "" : " '" + r.area_name + "'") << "  at (" << fixed(e.ground_m.x(), 2)
      << ", " << fixed(e.ground_m.y(), 2) << ") m, " << fixed(e.ground_velocity_mps.norm(), 2) << " m/s"
      << (e.track_deleted ? "  (track ended)" : "") << "\n";
  }
  return o.str();
}

cv::Scalar id_colour(uint64_t id) {
  // Golden-ratio hue steps: neighbouring ids get far-apart hues; full saturation and value.
  const double hue = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 230, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const auto c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

cv::Mat draw_frame(const cv::Mat& frame, const TracksLog& log, size_t frame_pos,
                   const std::optional<GroundOverlay>& overlay, const FrameDrawOptions& options) {
  if (frame.empty() || frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3)) {
    throw usage_error("draw_frame: needs a mono8 or BGR 8-bit frame");
  }
  if (frame_pos >= log.frames.size()) throw usage_error("draw_frame: frame position out of range");
  cv::Mat out;
  if (frame.channels() == 1) cv::cvtColor(frame, out, cv::COLOR_GRAY2BGR);
  else out = frame.clone();
  const FrameTracks& f = log.frames[frame_pos];
  const double scale = std::max(0.35, out.cols / 1000.0);  // text size for the frame's size

  if (overlay) {
    const auto inside = occupied_at(log, f.stamp_ns);
    for (const auto& a : overlay->areas) {
      const bool occupied = std::any_of(inside.begin(), inside.end(), [&](const auto& k) { return k.first == a.id; });
      const cv::Scalar c = occupied ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 200, 255);
      for (const auto& run : area_in_image(a, overlay->map)) {
        cv::polylines(out, run, false, c, occupied ? 2 : 1, cv::LINE_AA);
      }
      if (const auto label = overlay->map.ground_to_image(a.polygon_m.front())) {
        cv::putText(out, a.name.empty() ? "area " + std::to_string(a.id) : a.name, pt(*label) + cv::Point(3, -3),
                    cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
      }
    }
  }

  // Trails: the centroids of the last trail_frames frames, per id.
  std::map<uint64_t, std::vector<cv::Point>> trails;
  const size_t first = frame_pos >= options.trail_frames ? frame_pos - options.trail_frames : 0;
  for (size_t i = first; i <= frame_pos; ++i) {
    for (const Track& t : log.frames[i].tracks) {
      if (t.state != TrackState::kTentative) trails[t.id].push_back(pt(t.centroid_px));
    }
  }
  for (const Track& t : f.tracks) {
    const cv::Rect box(pt({t.box_px.x, t.box_px.y}), cv::Size(static_cast<int>(std::lround(t.box_px.width)),
                                                               static_cast<int>(std::lround(t.box_px.height))));
    if (t.state == TrackState::kTentative) {
      if (options.tentative) cv::rectangle(out, box, cv::Scalar(160, 160, 160), 1);
      continue;
    }
    const cv::Scalar c = id_colour(t.id);
    const auto trail = trails.find(t.id);
    if (trail != trails.end() && trail->second.size() > 1) cv::polylines(out, trail->second, false, c, 1, cv::LINE_AA);
    if (t.state == TrackState::kLost) draw_dashed_rect(out, box, c);
    else cv::rectangle(out, box, c, 2);
    cv::circle(out, pt(t.bottom_px), 3, c, cv::FILLED, cv::LINE_AA);
    cv::putText(out, std::to_string(t.id), box.tl() + cv::Point(0, -3), cv::FONT_HERSHEY_SIMPLEX, scale, c, 1,
                cv::LINE_AA);
  }
  const int64_t t0 = log.frames.front().stamp_ns;
  const std::string caption = "frame " + std::to_string(f.frame_index) + "  t=" +
                              fixed(time::ns_to_s(f.stamp_ns - t0), 1) + " s  " + std::to_string(f.tracks.size()) +
                              " tracks";
  cv::putText(out, caption, {6, out.rows - 8}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(out, caption, {6, out.rows - 8}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return out;
}

std::vector<size_t> contact_sheet_frames(const TracksLog& log, size_t count) {
  std::vector<size_t> candidates;
  for (size_t i = 0; i < log.frames.size(); ++i) {
    const auto& tr = log.frames[i].tracks;
    if (std::any_of(tr.begin(), tr.end(), [](const Track& t) { return t.state == TrackState::kConfirmed; })) {
      candidates.push_back(i);
    }
  }
  if (candidates.empty()) {
    candidates.resize(log.frames.size());
    for (size_t i = 0; i < candidates.size(); ++i) candidates[i] = i;
  }
  if (count == 0 || candidates.empty()) return {};
  if (candidates.size() <= count) return candidates;
  std::vector<size_t> out;
  for (size_t k = 0; k < count; ++k) {
    // Evenly spaced, first and last included.
    const size_t idx = count == 1 ? 0 : k * (candidates.size() - 1) / (count - 1);
    out.push_back(candidates[idx]);
  }
  return out;
}

cv::Mat contact_sheet(const std::vector<cv::Mat>& tiles, int columns, int tile_width_px) {
  if (tiles.empty() || columns < 1 || tile_width_px < 16) throw usage_error("contact_sheet: no tiles or bad layout");
  const cv::Size src = tiles.front().size();
  const int tile_h = std::max(1, static_cast<int>(std::lround(static_cast<double>(tile_width_px) * src.height / src.width)));
  const int cols = std::min<int>(columns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  constexpr int kGap = 4;
  cv::Mat sheet(rows * (tile_h + kGap) + kGap, cols * (tile_width_px + kGap) + kGap, CV_8UC3, cv::Scalar(40, 40, 40));
  for (size_t i = 0; i < tiles.size(); ++i) {
    if (tiles[i].size() != src || tiles[i].type() != CV_8UC3) throw usage_error("contact_sheet: tiles differ");
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    cv::Mat dst = sheet(cv::Rect(kGap + c * (tile_width_px + kGap), kGap + r * (tile_h + kGap), tile_width_px, tile_h));
    cv::resize(tiles[i], dst, dst.size(), 0, 0, cv::INTER_AREA);
  }
  return sheet;
}

cv::Mat draw_ground_tracks(const TracksLog& log, const std::vector<CriticalArea>& areas, int width_px, int height_px) {
  std::map<uint64_t, viz::Series> series;
  std::map<uint64_t, uint32_t> length;
  for (const auto& f : log.frames) {
    for (const Track& t : f.tracks) {
      if (t.state != TrackState::kConfirmed || !t.has_ground) continue;
      auto& s = series[t.id];
      s.x.push_back(t.ground_m.x());
      s.y.push_back(t.ground_m.y());
      ++length[t.id];
    }
  }
  if (series.empty()) return {};
  // Legend: the areas and the eight longest tracks (a real scene has hundreds of ids).
  std::vector<std::pair<uint32_t, uint64_t>> by_length;
  for (const auto& [id, n] : length) by_length.emplace_back(n, id);
  std::sort(by_length.begin(), by_length.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::set<uint64_t> named;
  for (size_t i = 0; i < by_length.size() && i < 8; ++i) named.insert(by_length[i].second);

  std::vector<viz::Series> all;
  for (const auto& a : areas) {
    viz::Series s;
    s.label = "area " + std::to_string(a.id) + (a.name.empty() ? "" : " " + a.name);
    for (const auto& v : a.polygon_m) {
      s.x.push_back(v.x());
      s.y.push_back(v.y());
    }
    if (!a.polygon_m.empty()) {
      s.x.push_back(a.polygon_m.front().x());
      s.y.push_back(a.polygon_m.front().y());
    }
    s.colour = cv::Scalar(0, 0, 220);
    s.thickness_px = 3;
    all.push_back(std::move(s));
  }
  for (auto& [id, s] : series) {
    s.colour = id_colour(id);
    s.thickness_px = named.count(id) ? 2 : 1;
    if (named.count(id)) s.label = "track " + std::to_string(id) + " (" + std::to_string(length[id]) + " frames)";
    all.push_back(std::move(s));
  }
  viz::PlotOptions o;
  o.width_px = width_px;
  o.height_px = height_px;
  o.title = "ground tracks (confirmed) and critical areas";
  o.x_label = "x [m]";
  o.y_label = "y [m]";
  return viz::plot_lines(all, o);
}

}  // namespace argus::surveillance::report
