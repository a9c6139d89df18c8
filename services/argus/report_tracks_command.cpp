// argus report tracks RECORDING -o OUT: the tracks of a recorded surveillance run drawn over
// its camera frames (a contact sheet PNG or a video), a plot of the ground tracks, and the
// summary (services/surveillance_tracker/report does the work; this reads the recording).

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <iostream>
#include <map>

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "common/config/loader.hpp"
#include "common/convert/image.hpp"
#include "common/core/error.hpp"
#include "common/dds/cdr_decode.hpp"
#include "common/dds/topics.hpp"
#include "common/record/mcap_reader.hpp"
#include "common/viz/line_plot.hpp"
#include "services/argus/commands.hpp"
#include "services/surveillance_tracker/config.hpp"
#include "services/surveillance_tracker/report/tracks_report.hpp"
#include "services/surveillance_tracker/wire.hpp"

namespace argus::cli {
namespace {

namespace sr = surveillance::report;

struct TracksOptions {
  std::string file, out, config, ground_plot;
  std::string image_topic = topics::kCameraImage;
  std::string tracks_topic = topics::kSurveillanceTracks;
  std::string event_topic = topics::kSurveillanceZoneEvent;
  size_t frames = 12;
  int columns = 4;
  int tile_width_px = 480;
};

struct ReadCounts {
  uint64_t track_lists = 0, events = 0, images = 0, undecodable = 0;
};

// Pass 1: every TrackList and ZoneEvent, and how many images there are.
sr::TracksLog read_tracks(const TracksOptions& o, ReadCounts& counts) {
  sr::TracksLog log;
  msg::TrackList list;
  msg::ZoneEvent event;
  const auto on_message = [&](const std::string& topic, const record::MessageView& m) {
    if (topic == o.tracks_topic) {
      if (!dds::decode_cdr<msg::TrackListPubSubType>(m.data, list)) return (void)++counts.undecodable;
      ++counts.track_lists;
      sr::FrameTracks f;
      f.stamp_ns = list.header().stamp_ns();
      f.frame_index = list.frame_index();
      f.blobs = list.blobs();
      for (const auto& t : list.tracks()) f.tracks.push_back(surveillance::from_msg(t));
      log.frames.push_back(std::move(f));
    } else if (topic == o.event_topic) {
      if (!dds::decode_cdr<msg::ZoneEventPubSubType>(m.data, event)) return (void)++counts.undecodable;
      ++counts.events;
      sr::ZoneEventRecord r;
      r.event = surveillance::from_msg(event);
      r.area_name = event.area_name().to_string();
      log.events.push_back(std::move(r));
    } else if (topic == o.image_topic) {
      ++counts.images;
    }
  };
  const record::ScanReport r = record::scan_mcap_by_topic(o.file, on_message);
  for (const auto& p : r.problems) std::cerr << "argus report: " << o.file << ": " << p << "\n";
  return log;
}

// Pass 2: the images whose stamp has a TrackList, each handed to `use` with its position in
// log.frames (exact-stamp match, DESIGN.md §3). Returns the images matched.
uint64_t for_each_frame(const TracksOptions& o, const sr::TracksLog& log,
                        const std::function<bool(size_t)>& wanted,
                        const std::function<void(const cv::Mat&, size_t)>& use, ReadCounts& counts) {
  std::map<int64_t, size_t> pos_of;
  for (size_t i = 0; i < log.frames.size(); ++i) pos_of.emplace(log.frames[i].stamp_ns, i);
  std::map<uint16_t, std::string> topic_of;
  msg::Image image;
  uint64_t matched = 0;
  record::ScanVisitor v;
  v.on_channel = [&](const record::ChannelRecord& c) { topic_of[c.id] = c.topic; };
  v.on_message = [&](const record::MessageView& m) {
    const auto it = topic_of.find(m.channel_id);
    if (it == topic_of.end() || it->second != o.image_topic) return;
    if (!dds::decode_cdr<msg::ImagePubSubType>(m.data, image)) return (void)++counts.undecodable;
    const auto p = pos_of.find(image.header().stamp_ns());
    if (p == pos_of.end() || !wanted(p->second)) return;
    std::string error;
    cv::Mat view = convert::view(image, &error);
    if (view.empty()) return (void)++counts.undecodable;
    cv::Mat bgr;
    if (image.encoding() == "rgb8") cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
    else bgr = view;
    ++matched;
    use(bgr, p->second);
  };
  (void)record::scan_mcap(o.file, v);  // problems were reported by the first pass
  return matched;
}

std::optional<sr::GroundOverlay> overlay_from(const std::string& path) {
  if (path.empty()) return std::nullopt;
  config::SurveillanceTrackerConfig cfg;
  config::LoadedConfig loaded;
  config::load(path, {}, &cfg, &loaded);
  surveillance::check_config(cfg, loaded);
  const surveillance::SurveillanceParams p = surveillance::params_of(cfg);
  if (p.ground.image_points_px.empty()) return std::nullopt;
  const auto fit = estimation::fit_ground_plane_map(p.ground.image_points_px, p.ground.ground_points_m);
  sr::GroundOverlay g;
  g.map = fit.map;
  g.areas = p.zones.areas;
  return g;
}

bool is_video(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".avi" || ext == ".mp4" || ext == ".mkv";
}

int run_tracks(const TracksOptions& o) {
  ReadCounts counts;
  const sr::TracksLog log = read_tracks(o, counts);
  if (counts.track_lists == 0) {
    throw usage_error(o.file + ": no TrackList messages on '" + o.tracks_topic +
                      "'; record the scenario with " + o.tracks_topic + " (deploy/surveillance_vtest/launch.pbtxt does)");
  }
  const sr::TracksSummary s = sr::summarize(log);
  std::cout << sr::format_summary(s, log);
  const auto overlay = overlay_from(o.config);
  if (!o.out.empty()) {
    if (counts.images == 0) {
      throw usage_error(o.file + ": no images on '" + o.image_topic + "' to draw the tracks on (record " +
                        o.image_topic + ", or pass --image-topic)");
    }
    if (is_video(o.out)) {
      cv::VideoWriter writer;
      const double fps = s.duration_s > 0 ? static_cast<double>(s.frames - 1) / s.duration_s : 10.0;
      const uint64_t n = for_each_frame(
          o, log, [](size_t) { return true; },
          [&](const cv::Mat& frame, size_t pos) {
            const cv::Mat drawn = sr::draw_frame(frame, log, pos, overlay);
            if (!writer.isOpened() &&
                !writer.open(o.out, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, drawn.size())) {
              throw runtime_error(o.out + ": cannot open a video writer (MJPG)");
            }
            writer.write(drawn);
          },
          counts);
      std::cout << "video: " << o.out << " (" << n << " frames)\n";
    } else {
      const auto picks = sr::contact_sheet_frames(log, o.frames);
      std::map<size_t, cv::Mat> tiles;
      (void)for_each_frame(
          o, log, [&](size_t pos) { return std::binary_search(picks.begin(), picks.end(), pos); },
          [&](const cv::Mat& frame, size_t pos) { tiles.emplace(pos, sr::draw_frame(frame, log, pos, overlay)); },
          counts);
      if (tiles.empty()) throw usage_error(o.file + ": no image has the stamp of a TrackList");
      std::vector<cv::Mat> ordered;
      for (auto& [pos, t] : tiles) ordered.push_back(t);
      viz::write_png(o.out, sr::contact_sheet(ordered, o.columns, o.tile_width_px));
      std::cout << "contact sheet: " << o.out << " (" << ordered.size() << " frames)\n";
    }
  }
  std::string ground = o.ground_plot;
  if (ground.empty() && !o.out.empty()) {
    const std::filesystem::path p(o.out);
    ground = (p.parent_path() / (p.stem().string() + "_ground.png")).string();
  }
  if (!ground.empty()) {
    const cv::Mat plot = sr::draw_ground_tracks(log, overlay ? overlay->areas : std::vector<surveillance::CriticalArea>{});
    if (plot.empty()) {
      std::cout << "note: no track has a ground position (no ground plane in the tracker's config): no ground plot\n";
    } else {
      viz::write_png(ground, plot);
      std::cout << "ground plot: " << ground << "\n";
    }
  }
  if (counts.undecodable > 0) std::cout << "note: " << counts.undecodable << " messages could not be decoded (skipped)\n";
  return 0;
}

}  // namespace

std::function<int()> add_report_tracks(CLI::App& report) {
  auto o = std::make_shared<TracksOptions>();
  auto* tracks = report.add_subcommand("tracks", "Tracks of a recorded surveillance run: summary, frames, ground plot");
  tracks->add_option("file", o->file, "Recording (.mcap) with surveillance/tracks (and camera/image for pictures)")
      ->required()
      ->check(CLI::ExistingFile);
  tracks->add_option("-o,--output", o->out,
                     "Frames with tracks drawn: a contact sheet (.png) or every frame as a video (.avi, MJPG)");
  tracks->add_option("--config", o->config,
                     "The tracker's config (text SurveillanceTrackerConfig): draws its critical areas");
  tracks->add_option("--ground-plot", o->ground_plot, "Ground-track plot (PNG; default: OUT's stem + _ground.png)");
  tracks->add_option("--frames", o->frames, "Frames on the contact sheet")->check(CLI::Range(1, 200));
  tracks->add_option("--columns", o->columns, "Columns of the contact sheet")->check(CLI::Range(1, 20));
  tracks->add_option("--image-topic", o->image_topic, "Camera image topic in the recording");
  tracks->add_option("--tracks-topic", o->tracks_topic, "TrackList topic in the recording");
  tracks->add_option("--event-topic", o->event_topic, "ZoneEvent topic in the recording");
  tracks->footer("Prints frames, ids, the longest track and every intrusion and exit. Exit 0 when the recording\n"
                 "could be read.");
  return [o, tracks]() -> int { return tracks->parsed() ? run_tracks(*o) : -1; };
}

}  // namespace argus::cli
