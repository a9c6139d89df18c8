#include "services/binocular_tracker/node.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "common/app/service_cli.hpp"
#include "common/convert/geometry.hpp"
#include "common/convert/image.hpp"
#include "common/core/error.hpp"
#include "common/core/format.hpp"
#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/topics.hpp"
#include "common/kinematics/pan_tilt_head.hpp"
#include "services/binocular_tracker/wire.hpp"

namespace argus::gaze {
namespace {

using format::fixed;

bool lockstep_of(const config::BinocularTrackerConfig& cfg) { return cfg.dds().time_mode() == config::LOCKSTEP; }

// The camera and the dynamics write losslessly in lockstep and as streams in real time.
std::string image_profile(bool lockstep) { return lockstep ? qos::kLossless : qos::kImageStream; }
std::string state_profile(bool lockstep) { return lockstep ? qos::kLossless : qos::kStateStream; }
dds::ReaderOptions depth(bool lockstep) { return dds::ReaderOptions{lockstep ? 4096u : 4u}; }

EyeIntrinsics intrinsics_of(const msg::CameraInfo& info) {
  return {.fx_px = info.fx_px(), .fy_px = info.fy_px(), .cx_px = info.cx_px(), .cy_px = info.cy_px()};
}

/// A view of the image as the core reads it (BGR for 3 channels); empty with `error` set.
cv::Mat frame_of(const msg::Image& image, cv::Mat& bgr, std::string* error) {
  cv::Mat m = convert::view(image, error);
  if (!m.empty() && image.encoding() == "rgb8") {
    cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
    return bgr;
  }
  return m;
}

/// `crop` centred in a side x side canvas of its type (crops clipped at the image border are smaller).
cv::Mat padded(const cv::Mat& crop, int side) {
  if (crop.cols == side && crop.rows == side) return crop;
  cv::Mat out(side, side, crop.type(), cv::Scalar::all(0));
  const int w = std::min(crop.cols, side), h = std::min(crop.rows, side);
  crop(cv::Rect(0, 0, w, h)).copyTo(out(cv::Rect((side - w) / 2, (side - h) / 2, w, h)));
  return out;
}

}  // namespace

std::string format_summary(const GazeSummary& s) {
  std::ostringstream out;
  out << "argus-gaze: " << s.frames << " stereo frames in " << fixed(s.elapsed_s, 1) << " s, " << s.commands
      << " head commands, " << s.transitions << " state transitions, final state " << s.final_state;
  if (s.first_cue_s >= 0) out << ", first intruder at " << fixed(s.first_cue_s, 2) << " s";
  if (s.first_fixation_s >= 0) out << ", fixated at " << fixed(s.first_fixation_s, 2) << " s";
  out << ", " << s.intrusions << " intrusions seen, " << s.bad_frames << " bad frames";
  if (s.unknown_intruders > 0) out << ", " << s.unknown_intruders << " intrusions of unknown tracks ignored";
  if (s.incomplete > 0) out << ", " << s.incomplete << " frames without all their parts";
  if (s.dropped > 0) out << ", " << s.dropped << " frames skipped (the tracker fell behind)";
  const GazeTrackerCounters& c = s.counters;
  out << "; cues " << c.cues << " (" << c.ignored_cues << " ignored), flow failures " << c.flow_failures
      << ", flows overruled by the correlation " << c.flow_overruled << ", template refreshes " << c.template_refreshes << ", inconsistent matches " << c.inconsistent_matches
      << ", targets acquired by motion " << c.acquired_by_motion << " (at the centre " << c.acquired_at_centre << ")"
      << ", handovers to another track of the same person " << c.track_handovers << "\n";
  return out.str();
}

GazeNode::GazeNode(const config::BinocularTrackerConfig& cfg, uint32_t domain, app::ShutdownSignal& shutdown)
    : cfg_(cfg),
      shutdown_(shutdown),
      lockstep_(lockstep_of(cfg)),
      cues_configured_(!cfg.tracks_topic().empty()),
      // The core first: a bad parameter fails before any DDS entity exists.
      tracker_(setup_of(cfg)),
      participant_(app::participant_options(cfg.dds(), domain, cfg.name())),
      status_(participant_, cfg.name(), cfg.dds().status_period_s()),
      left_reader_(participant_, cfg.left_image_topic(), image_profile(lockstep_), depth(lockstep_)),
      right_reader_(participant_, cfg.right_image_topic(), image_profile(lockstep_), depth(lockstep_)),
      left_info_reader_(participant_, topics::camera_info_sibling(cfg.left_image_topic()), image_profile(lockstep_),
                        depth(lockstep_)),
      right_info_reader_(participant_, topics::camera_info_sibling(cfg.right_image_topic()), image_profile(lockstep_),
                         depth(lockstep_)),
      head_reader_(participant_, cfg.head_state_topic(), state_profile(lockstep_), depth(lockstep_)),
      command_writer_(participant_, cfg.command_topic(), state_profile(lockstep_)),
      status_writer_(participant_, cfg.status_topic(), state_profile(lockstep_)),
      steps_(participant_, cfg.name(), lockstep_) {
  if (cues_configured_) {
    tracks_reader_ = std::make_unique<dds::Reader<msg::TrackListPubSubType>>(
        participant_, cfg.tracks_topic(), state_profile(lockstep_), depth(lockstep_));
    // Events are always lossless (argus-surveillance writes them so): none may be missed.
    events_reader_ = std::make_unique<dds::Reader<msg::ZoneEventPubSubType>>(
        participant_, cfg.zone_event_topic(), qos::kLossless, dds::ReaderOptions{4096u});
  }
  if (!cfg.fovea_topic().empty()) {
    fovea_writer_ = std::make_unique<dds::Writer<msg::ImagePubSubType>>(participant_, cfg.fovea_topic(),
                                                                        image_profile(lockstep_));
  }
  command_msg_.header().frame_id("head");
  status_msg_.header().frame_id("head");
  fovea_msg_.header().frame_id("head/fovea");
  ARGUS_INFO("gaze on '" << cfg.left_image_topic() << "' + '" << cfg.right_image_topic() << "' at the states of '"
                         << cfg.head_state_topic() << "', cues from "
                         << (cues_configured_ ? "'" + cfg.tracks_topic() + "'" : std::string("nowhere (no tracks_topic)"))
                         << " -> '" << cfg.command_topic() << "', '" << cfg.status_topic() << "'; "
                         << (lockstep_ ? "lockstep" : "real time"));
  status_.set_state(msg::SERVICE_READY, "waiting for stereo frames");
}

GazeNode::Parts& GazeNode::parts_of(int64_t stamp) {
  auto [it, fresh] = pending_.try_emplace(stamp);
  if (fresh) it->second.first_seen = std::chrono::steady_clock::now();
  return it->second;
}

bool GazeNode::drain() {
  bool any = false;
  // A stamp at or before the last handled one is late (or repeated): it can no longer be used.
  auto late = [&](int64_t stamp) { return stamp <= last_stamp_; };
  msg::Image image;
  while (left_reader_.take(image)) {
    status_.add_in();
    any = true;
    if (!late(image.header().stamp_ns())) parts_of(image.header().stamp_ns()).left = image;
  }
  while (right_reader_.take(image)) {
    status_.add_in();
    any = true;
    if (!late(image.header().stamp_ns())) parts_of(image.header().stamp_ns()).right = image;
  }
  msg::CameraInfo info;
  while (left_info_reader_.take(info)) {
    any = true;
    if (!late(info.header().stamp_ns())) parts_of(info.header().stamp_ns()).left_info = info;
  }
  while (right_info_reader_.take(info)) {
    any = true;
    if (!late(info.header().stamp_ns())) parts_of(info.header().stamp_ns()).right_info = info;
  }
  msg::HeadState head;
  while (head_reader_.take(head)) {
    any = true;
    if (!late(head.header().stamp_ns())) parts_of(head.header().stamp_ns()).head = head;
  }
  if (tracks_reader_) {
    msg::TrackList list;
    while (tracks_reader_->take(list)) {
      any = true;
      status_.add_in();
      if (lockstep_) {
        if (!late(list.header().stamp_ns())) tracks_[list.header().stamp_ns()] = list;
      } else {
        latest_tracks_ = list;
      }
    }
    msg::ZoneEvent event;
    while (events_reader_->take(event)) {
      any = true;
      status_.add_in();
      events_[event.header().stamp_ns()].push_back(event);
    }
  }
  return any;
}

bool GazeNode::cues_ready(int64_t stamp) const {
  if (!cues_configured_ || !lockstep_) return true;
  const auto it = tracks_.find(stamp);
  if (it == tracks_.end()) return false;
  const auto ev = events_.find(stamp);
  const size_t have = ev == events_.end() ? 0 : ev->second.size();
  return have >= it->second.zone_events();
}

void GazeNode::cue(int64_t stamp, GazeSummary& s) {
  if (!cues_configured_) return;
  const msg::TrackList* list = nullptr;
  if (lockstep_) {
    const auto it = tracks_.find(stamp);
    if (it != tracks_.end()) list = &it->second;
  } else if (latest_tracks_) {
    list = &*latest_tracks_;
  }
  const auto listed = [](const msg::TrackList& l, uint64_t id) {
    return std::any_of(l.tracks().begin(), l.tracks().end(), [id](const msg::Track& t) { return t.id() == id; });
  };
  // The events up to this frame, in stamp order (within a stamp, in the order written).
  while (!events_.empty() && events_.begin()->first <= stamp) {
    for (const msg::ZoneEvent& e : events_.begin()->second) {
      if (e.kind() == msg::ZONE_INTRUSION) {
        // The tracker raises an intrusion for a track of its list of the same stamp. One that
        // is not in it names no track this service could ever follow: kept, it would hold the
        // place of the earliest intruder and starve every real one.
        if (list != nullptr && list->header().stamp_ns() == e.header().stamp_ns() && list->tracks_dropped() == 0 &&
            !listed(*list, e.track_id())) {
          ++s.unknown_intruders;
          status_.add_input_error();
          ARGUS_WARN("intrusion at t = " << fixed(time::ns_to_s(e.header().stamp_ns()), 3) << " s names track "
                                         << e.track_id() << ", which the track list of that stamp does not have: ignored");
          continue;
        }
        intruders_.try_emplace(e.track_id(), e.header().stamp_ns());
        ++s.intrusions;
      } else {
        intruders_.erase(e.track_id());
      }
    }
    events_.erase(events_.begin());
  }
  if (list != nullptr) {
    // Following a track: cue it while the tracker has it (also once it has left the area: the
    // cross-check compares with it). Waiting: the earliest open intrusion.
    const uint64_t followed = tracker_.state() != GazeState::kWaiting ? status_msg_.track_id() : 0;
    uint64_t chosen = 0;
    if (followed != 0) {
      chosen = followed;
    } else {
      int64_t earliest = 0;
      for (const auto& [id, since] : intruders_) {
        if (!listed(*list, id)) continue;  // not tracked now (lost, or not in the latest list yet)
        if (chosen == 0 || since < earliest) {
          chosen = id;
          earliest = since;
        }
      }
    }
    std::vector<std::pair<uint32_t, Eigen::Vector2d>> others;
    for (const msg::Track& t : list->tracks()) {
      if (t.id() != chosen && t.has_ground()) others.emplace_back(static_cast<uint32_t>(t.id()), Eigen::Vector2d{t.ground_m().x(), t.ground_m().y()});
    }
    for (const msg::Track& t : list->tracks()) {
      if (t.id() != chosen || !t.has_ground()) continue;
      if (followed == 0 && s.first_cue_s < 0) s.first_cue_s = time::ns_to_s(stamp);
      tracker_.cue({.track_id = static_cast<uint32_t>(t.id()),
                    .stamp_ns = list->header().stamp_ns(),
                    .ground_m = {t.ground_m().x(), t.ground_m().y()},
                    .ground_velocity_mps = {t.ground_velocity_mps().x(), t.ground_velocity_mps().y()},
                    .others = others});
    }
  }
  tracks_.erase(tracks_.begin(), tracks_.upper_bound(stamp));
}

void GazeNode::check_geometry(const msg::HeadState& head) {
  if (geometry_checked_) return;
  const kinematics::EyePoses eyes = kinematics::eye_poses(
      tracker_.setup().geometry, {head.pan_rad(), head.tilt_rad(), head.vergence_left_rad(), head.vergence_right_rad()});
  const Eigen::Isometry3d left = convert::from_msg(head.T_world_left_camera());
  const Eigen::Isometry3d right = convert::from_msg(head.T_world_right_camera());
  const auto off = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return std::max((a.translation() - b.translation()).norm(),
                    Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle());
  };
  const double d = std::max(off(eyes.T_world_left_camera, left), off(eyes.T_world_right_camera, right));
  if (!std::isfinite(d)) return;  // a NaN state: checked on the next good one
  geometry_checked_ = true;
  // 1 mm / 1 mrad: the same construction gives the same poses to rounding.
  if (d > 1e-3) {
    throw usage_error("the head in this config (head.x_m/y_m/z_m/yaw_deg/tilt_height_m/eye_forward_m) differs from "
                      "the simulated head on '" + cfg_.head_state_topic() + "': its eye poses are " +
                      fixed(d, 4) + " m/rad apart; configure argus-gaze's head as argus-dynamics' head");
  }
}

uint32_t GazeNode::publish_commands(const std::vector<TimedHeadCommand>& commands, int64_t stamp, GazeSummary& s) {
  std::vector<TimedHeadCommand> send = commands;
  if (send.empty()) {
    // Nothing new (bad input): the last command again, stamped for this frame: the lockstep
    // master waits for one, and the plant goes on as it was told.
    TimedHeadCommand hold;
    if (last_command_) hold = *last_command_;
    else hold.command.lens = {tracker_.setup().tracker.zoom_mm, 0.0, 16.0};  // before any: stand still
    hold.stamp_ns = stamp;
    send.push_back(hold);
  }
  uint32_t n = 0;
  for (size_t i = 0; i < send.size(); ++i) {
    if (!lockstep_ && i > 0) {
      // Real time: each command when the wall clock reaches its stamp (the head states are
      // wall-clock stamped in REALTIME mode), at most one frame period ahead.
      const int64_t wait = std::min(send[i].stamp_ns - time::wall_clock_ns(), tracker_.setup().tracker.frame_period_ns);
      if (wait > 0 && shutdown_.wait_for(std::chrono::nanoseconds(wait))) break;
    }
    to_msg(send[i], command_msg_);
    command_msg_.header().seq(command_seq_++);
    if (command_writer_.write(command_msg_)) {
      ++n;
      ++s.commands;
    } else {
      ARGUS_WARN("the head command for t = " << fixed(time::ns_to_s(send[i].stamp_ns), 3) << " s could not be written");
    }
  }
  last_command_ = send.back();
  return n;
}

bool GazeNode::fovea_image(const GazeOutput& out, cv::Mat& side_by_side) const {
  if (out.left_fovea.empty() || out.right_fovea.empty() || out.left_fovea.type() != out.right_fovea.type()) {
    return false;
  }
  const int side = tracker_.setup().tracker.fovea_crop_px;
  cv::hconcat(padded(out.left_fovea, side), padded(out.right_fovea, side), side_by_side);
  return side_by_side.depth() == CV_8U && (side_by_side.channels() == 1 || side_by_side.channels() == 3);
}

uint32_t GazeNode::handle(int64_t stamp, Parts& parts, GazeSummary& s) {
  cue(stamp, s);
  GazeOutput out;
  bool stepped = false;
  if (parts.complete()) {
    std::string left_error, right_error;
    StereoFrame frame;
    frame.stamp_ns = stamp;
    frame.left = frame_of(*parts.left, left_bgr_, &left_error);
    frame.right = frame_of(*parts.right, right_bgr_, &right_error);
    if (frame.left.empty() || frame.right.empty()) {
      ARGUS_WARN("stereo frame at t = " << fixed(time::ns_to_s(stamp), 3) << " s skipped: "
                                        << (frame.left.empty() ? "left: " + left_error : "right: " + right_error));
    } else {
      frame.head = from_msg(*parts.head);
      frame.left_camera = intrinsics_of(*parts.left_info);
      frame.right_camera = intrinsics_of(*parts.right_info);
      check_geometry(*parts.head);
      try {
        out = tracker_.step(frame);
        stepped = true;
        if (!out.status.frame_ok) {
          // The core's input check (GazeTracker::step): images, head state, lens, intrinsics.
          ARGUS_WARN("stereo frame at t = " << fixed(time::ns_to_s(stamp), 3)
                                            << " s skipped: the tracker refused its input (images of another size or "
                                               "too small, or NaN/Inf in the head state, lens or camera_info); the "
                                               "last command held");
        }
      } catch (const cv::Exception& e) {
        // Design rule 5: input OpenCV cannot process is a bad frame, not a crash.
        ARGUS_WARN("stereo frame at t = " << fixed(time::ns_to_s(stamp), 3) << " s skipped: " << e.what());
      }
    }
  }
  if (!stepped || !out.status.frame_ok) {
    ++s.bad_frames;
    status_.add_input_error();
    out = GazeOutput{};
    out.status.stamp_ns = stamp;
    out.status.state = tracker_.state();
    out.status.track_id = static_cast<uint32_t>(status_msg_.track_id());
  }
  uint32_t n = publish_commands(out.commands, stamp, s);
  to_msg(out, tracker_.counters(), s.commands, status_msg_);
  status_msg_.header().stamp_ns(stamp);
  status_msg_.header().seq(status_seq_++);
  if (status_writer_.write(status_msg_)) ++n;
  else ARGUS_WARN("the gaze status of t = " << fixed(time::ns_to_s(stamp), 3) << " s could not be written");
  if (fovea_writer_ && fovea_image(out, fovea_)) {
    convert::to_msg(fovea_, fovea_.channels() == 1 ? "mono8" : "bgr8", fovea_msg_);
    fovea_msg_.header().stamp_ns(stamp);
    fovea_msg_.header().seq(status_seq_ - 1);
    if (fovea_writer_->write(fovea_msg_)) ++n;
  }
  if (out.transition) {
    ++s.transitions;
    const GazeTransition& t = *out.transition;
    if (t.from == GazeState::kFixation && t.to == GazeState::kPursuit && s.first_fixation_s < 0) {
      s.first_fixation_s = time::ns_to_s(stamp);
    }
    ARGUS_INFO(fixed(time::ns_to_s(stamp), 2) << " s: " << to_string(t.from) << " -> " << to_string(t.to) << " ("
                                              << to_string(t.cause) << (t.detail.empty() ? "" : ": " + t.detail)
                                              << ")");
  }
  if (out.status.position_valid) s.last_depth_m = out.status.depth_m;
  ++s.frames;
  status_.add_out(n);
  return n;
}

GazeSummary GazeNode::run() {
  GazeSummary s;
  const auto start = std::chrono::steady_clock::now();
  const auto sync_timeout = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(cfg_.sync_timeout_s()));
  bool running = false;
  // After the stop signal the frames already complete are still handled: nothing delivered is lost.
  bool draining = false;
  while (true) {
    if (shutdown_.requested() && !draining) draining = true;
    const bool got = drain();
    bool progressed = false;
    while (!pending_.empty()) {
      auto it = pending_.begin();
      if (lockstep_) {
        // In stamp order; a frame goes when all its parts are in, or when they are given up.
        const bool ready = it->second.complete() && cues_ready(it->first);
        const bool expired = std::chrono::steady_clock::now() - it->second.first_seen > sync_timeout;
        if (!ready && !expired) break;
        if (!ready) {
          ++s.incomplete;
          ARGUS_WARN("the stereo frame at t = " << fixed(time::ns_to_s(it->first), 3) << " s goes on without "
                                                << (it->second.complete() ? "its track list" : "all its parts")
                                                << " after " << cfg_.sync_timeout_s() << " s");
        }
      } else {
        // Real time: the newest complete frame; the older ones are skipped.
        auto newest = pending_.end();
        for (auto j = pending_.begin(); j != pending_.end(); ++j) {
          if (j->second.complete()) newest = j;
        }
        if (newest == pending_.end()) {
          // Nothing complete: forget parts older than a second (their partners are lost).
          while (!pending_.empty() && std::chrono::steady_clock::now() - pending_.begin()->second.first_seen >
                                          std::chrono::seconds(1)) {
            ++s.incomplete;
            status_.add_dropped();
            ARGUS_WARN("the stereo frame at t = " << fixed(time::ns_to_s(pending_.begin()->first), 3)
                                                  << " s is dropped: not all its parts came within 1 s");
            pending_.erase(pending_.begin());
          }
          break;
        }
        // Older frames are skipped for the newest (real time keeps up): counted, not logged.
        for (auto j = pending_.begin(); j != newest; ++j) {
          if (j->second.complete()) ++s.dropped;
          else ++s.incomplete;
          status_.add_dropped();
        }
        pending_.erase(pending_.begin(), newest);
        it = pending_.begin();
      }
      if (!running) {
        status_.set_state(msg::SERVICE_RUNNING, "tracking");
        running = true;
      }
      const int64_t stamp = it->first;
      const uint32_t outputs = handle(stamp, it->second, s);
      last_stamp_ = stamp;
      pending_.erase(it);
      steps_.done(stamp, outputs);
      progressed = true;
    }
    if (draining && !got && !progressed) break;
    if (!got && !progressed) {
      // Wait for the next part (the head state comes first: the camera renders from it).
      msg::HeadState head;
      if (head_reader_.take(head, nullptr, std::chrono::milliseconds(draining ? 0 : 5)) &&
          head.header().stamp_ns() > last_stamp_) {
        parts_of(head.header().stamp_ns()).head = head;
      }
    }
  }
  s.counters = tracker_.counters();
  s.final_state = std::string(to_string(tracker_.state()));
  s.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  status_.set_state(msg::SERVICE_STOPPING, "stop signal");
  // Let reliable readers (the recorder, the plant) fetch the last outputs before the writers go.
  (void)command_writer_.wait_for_acknowledgments(std::chrono::milliseconds(1000));
  (void)status_writer_.wait_for_acknowledgments(std::chrono::milliseconds(1000));
  return s;
}

}  // namespace argus::gaze
