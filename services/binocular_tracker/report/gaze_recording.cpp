#include "services/binocular_tracker/report/gaze_recording.hpp"

#include <map>

#include "argus/msg/gazePubSubTypes.h"
#include "argus/msg/headPubSubTypes.h"
#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "common/convert/geometry.hpp"
#include "common/core/time.hpp"
#include "common/dds/cdr_decode.hpp"
#include "common/record/mcap_reader.hpp"
#include "services/vehicle_dynamics/core/head_plant.hpp"
#include "services/binocular_tracker/wire.hpp"

namespace argus::gaze::report {

GazeLog read_gaze_recording(const std::string& path, const GazeTopics& o, GazeReadCounts& counts) {
  GazeLog log;
  std::map<int64_t, msg::GazeStatus> status_at;
  std::map<int64_t, msg::HeadState> head_at;
  std::map<int64_t, msg::CameraInfo> info_at;
  msg::GazeStatus status;
  msg::HeadState head;
  msg::CameraInfo info;
  msg::ZoneEvent event;
  const auto on_message = [&](const std::string& topic, const record::MessageView& m) {
    if (topic == o.status) {
      if (!dds::decode_cdr<msg::GazeStatusPubSubType>(m.data, status)) return (void)++counts.undecodable;
      status_at[status.header().stamp_ns()] = status;
    } else if (topic == o.head) {
      if (!dds::decode_cdr<msg::HeadStatePubSubType>(m.data, head)) return (void)++counts.undecodable;
      head_at[head.header().stamp_ns()] = head;
    } else if (topic == o.left_info) {
      if (!dds::decode_cdr<msg::CameraInfoPubSubType>(m.data, info)) return (void)++counts.undecodable;
      info_at[info.header().stamp_ns()] = info;
    } else if (topic == o.command) {
      ++log.commands;
    } else if (topic == o.zone_event) {
      if (!dds::decode_cdr<msg::ZoneEventPubSubType>(m.data, event)) return (void)++counts.undecodable;
      if (event.kind() != msg::ZONE_INTRUSION) return;
      ++log.intrusions;
      const double t = time::ns_to_s(event.header().stamp_ns());
      if (log.first_intrusion_s < 0 || t < log.first_intrusion_s) log.first_intrusion_s = t;
    }
  };
  const record::ScanReport r = record::scan_mcap_by_topic(path, on_message);
  counts.problems = r.problems;
  counts.statuses = status_at.size();
  // Exact-stamp join (DESIGN.md §3): each status with the head state and the camera of its frame.
  for (const auto& [stamp, st] : status_at) {
    GazeFrame f;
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
      f.lens_zoom_mm = h->second.zoom_mm();
      f.lens_f_number = h->second.aperture_f();
      f.lens_focus_dioptre = dynamics::focus_dioptre_of_distance(h->second.focus_m());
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

}  // namespace argus::gaze::report
