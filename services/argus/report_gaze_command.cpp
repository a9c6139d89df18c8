// argus report gaze RECORDING [-o PICTURE.png] [--world WORLD.pbtxt]: what the binocular head
// did in a recorded surveillance run — when it was cued and fixated, the fixation error during
// pursuit, the depth error against the synthetic world's truth, every state transition with its
// cause — and a picture (services/binocular_tracker/report does the work; this reads the file).

#include <iostream>
#include <map>

#include "argus/msg/gazePubSubTypes.h"
#include "argus/msg/headPubSubTypes.h"
#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "common/config/loader.hpp"
#include "common/convert/geometry.hpp"
#include "common/core/error.hpp"
#include "common/core/time.hpp"
#include "common/dds/cdr_decode.hpp"
#include "common/dds/topics.hpp"
#include "common/record/mcap_reader.hpp"
#include "common/viz/line_plot.hpp"
#include "services/argus/commands.hpp"
#include "services/binocular_tracker/report/gaze_report.hpp"
#include "services/binocular_tracker/wire.hpp"
#include "world.pb.h"

namespace argus::cli {
namespace {

namespace gr = gaze::report;

struct GazeOptions {
  std::string file, out, world;
  std::string status_topic = topics::kGazeStatus;
  std::string head_topic = topics::kHeadState;
  std::string command_topic = topics::kHeadCommand;
  std::string event_topic = topics::kSurveillanceZoneEvent;
  std::string left_info_topic = "head/left/camera_info";
};

gr::GazeLog read_gaze(const GazeOptions& o, uint64_t& statuses, uint64_t& undecodable) {
  gr::GazeLog log;
  std::map<uint16_t, std::string> topic_of;
  std::map<int64_t, msg::GazeStatus> status_at;
  std::map<int64_t, msg::HeadState> head_at;
  std::map<int64_t, msg::CameraInfo> info_at;
  msg::GazeStatus status;
  msg::HeadState head;
  msg::CameraInfo info;
  msg::ZoneEvent event;
  record::ScanVisitor v;
  v.on_channel = [&](const record::ChannelRecord& c) { topic_of[c.id] = c.topic; };
  v.on_message = [&](const record::MessageView& m) {
    const auto it = topic_of.find(m.channel_id);
    if (it == topic_of.end()) return;
    const std::string& topic = it->second;
    if (topic == o.status_topic) {
      if (!dds::decode_cdr<msg::GazeStatusPubSubType>(m.data, status)) return (void)++undecodable;
      status_at[status.header().stamp_ns()] = status;
    } else if (topic == o.head_topic) {
      if (!dds::decode_cdr<msg::HeadStatePubSubType>(m.data, head)) return (void)++undecodable;
      head_at[head.header().stamp_ns()] = head;
    } else if (topic == o.left_info_topic) {
      if (!dds::decode_cdr<msg::CameraInfoPubSubType>(m.data, info)) return (void)++undecodable;
      info_at[info.header().stamp_ns()] = info;
    } else if (topic == o.command_topic) {
      ++log.commands;
    } else if (topic == o.event_topic) {
      if (!dds::decode_cdr<msg::ZoneEventPubSubType>(m.data, event)) return (void)++undecodable;
      if (event.kind() != msg::ZONE_INTRUSION) return;
      ++log.intrusions;
      const double t = time::ns_to_s(event.header().stamp_ns());
      if (log.first_intrusion_s < 0 || t < log.first_intrusion_s) log.first_intrusion_s = t;
    }
  };
  const record::ScanReport r = record::scan_mcap(o.file, v);
  for (const auto& p : r.problems) std::cerr << "argus report: " << o.file << ": " << p << "\n";
  statuses = status_at.size();
  // Exact-stamp join (DESIGN.md §3): each status with the head state and the camera of its frame.
  for (const auto& [stamp, st] : status_at) {
    gr::GazeFrame f;
    f.stamp_ns = stamp;
    f.state = std::string(gaze::name_of(st.state()));
    f.transitioned = st.transitioned();
    f.previous_state = std::string(gaze::name_of(st.previous_state()));
    f.cause = st.cause().to_string();
    f.detail = st.detail().to_string();
    f.track_id = st.track_id();
    f.frame_ok = st.frame_ok();
    f.target_visible = st.target_visible();
    f.left_error_px = convert::from_msg(st.left_error_px());
    f.right_error_px = convert::from_msg(st.right_error_px());
    f.position_valid = st.position_valid();
    f.target_world_m = convert::from_msg(st.target_world_m());
    f.depth_m = st.depth_m();
    f.ttc_valid = st.ttc_valid();
    f.time_to_contact_s = st.time_to_contact_s();
    f.aperture_f_number = st.aperture_f_number();
    f.focus_dioptre = st.focus_dioptre();
    f.cross_check_flagged = st.cross_check_flagged();
    if (const auto h = head_at.find(stamp); h != head_at.end()) {
      f.head_known = true;
      f.T_world_left = convert::from_msg(h->second.T_world_left_camera());
      f.T_world_right = convert::from_msg(h->second.T_world_right_camera());
      if (!log.head_base_m.allFinite()) log.head_base_m = 0.5 * (f.T_world_left.translation() + f.T_world_right.translation());
    }
    if (const auto c = info_at.find(stamp); c != info_at.end()) {
      f.cameras_known = true;
      f.fx_px = c->second.fx_px();
      f.fy_px = c->second.fy_px();
      f.cx_px = c->second.cx_px();
      f.cy_px = c->second.cy_px();
      f.width_px = static_cast<int>(c->second.width_px());
      f.height_px = static_cast<int>(c->second.height_px());
    }
    log.frames.push_back(std::move(f));
  }
  return log;
}

int run_gaze(const GazeOptions& o) {
  uint64_t statuses = 0, undecodable = 0;
  const gr::GazeLog log = read_gaze(o, statuses, undecodable);
  if (statuses == 0) {
    throw usage_error(o.file + ": no GazeStatus messages on '" + o.status_topic + "'; record the scenario with " +
                      o.status_topic + " (deploy/surveillance/launch.pbtxt does)");
  }
  std::unique_ptr<world::World> world;
  uint32_t intruder = 0;
  if (!o.world.empty()) {
    config::WorldConfig world_cfg;
    config::LoadedConfig loaded;
    config::load(o.world, {}, &world_cfg, &loaded);
    world = std::make_unique<world::World>(world_cfg);
    intruder = world_cfg.target_id();
  }
  const gr::GazeSummary s = gr::summarize(log, world.get(), intruder);
  std::cout << gr::format_summary(s, log);
  size_t without_head = 0;
  for (const auto& f : log.frames) without_head += f.head_known && f.cameras_known ? 0 : 1;
  if (world && without_head > 0) {
    std::cout << "note: " << without_head << " statuses without the head state or camera_info of their stamp (record "
              << o.head_topic << " and " << o.left_info_topic << "): no truth for them\n";
  }
  if (undecodable > 0) std::cout << "note: " << undecodable << " messages could not be decoded (skipped)\n";
  if (!o.out.empty()) {
    viz::write_png(o.out, gr::draw_report(log, s));
    std::cout << "picture: " << o.out << "\n";
  }
  return 0;
}

}  // namespace

std::function<int()> add_report_gaze(CLI::App& report) {
  auto o = std::make_shared<GazeOptions>();
  auto* gaze = report.add_subcommand("gaze", "The binocular head in a recorded surveillance run: fixation, pursuit, depth");
  gaze->add_option("file", o->file, "Recording (.mcap) with gaze/status, head/state, head/left/camera_info")
      ->required()
      ->check(CLI::ExistingFile);
  gaze->add_option("-o,--output", o->out,
                   "Picture (PNG): ground track against the truth, fixation error, depth and state over time");
  gaze->add_option("--world", o->world,
                   "World config (text WorldConfig) the run was rendered from, e.g. deploy/surveillance/world.pbtxt: "
                   "scores the fixation error and the depth against the truth (on its target_id; without one, on "
                   "the person under the first match)");
  gaze->add_option("--status-topic", o->status_topic, "GazeStatus topic in the recording");
  gaze->add_option("--head-topic", o->head_topic, "HeadState topic in the recording");
  gaze->add_option("--camera-info-topic", o->left_info_topic, "The left eye's CameraInfo topic");
  gaze->footer("Prints `result: fixated|not fixated`, fixated_s, fixation_delay_s, the errors in pursuit and the\n"
               "depth error (with --world), then every transition and its cause. Exit 0 when the recording\n"
               "could be read, whatever the result.");
  return [o, gaze]() -> int { return gaze->parsed() ? run_gaze(*o) : -1; };
}

}  // namespace argus::cli
