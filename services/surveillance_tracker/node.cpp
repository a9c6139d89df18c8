#include "services/surveillance_tracker/node.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <sstream>

#include "common/app/service_cli.hpp"
#include "common/convert/image.hpp"
#include "common/core/format.hpp"
#include "common/core/error.hpp"
#include "common/core/log.hpp"
#include "common/dds/qos_profiles.hpp"

namespace argus::surveillance {
namespace {

using format::fixed;

bool lockstep_of(const config::SurveillanceTrackerConfig& cfg) { return cfg.dds().time_mode() == config::LOCKSTEP; }

std::string image_profile(const config::SurveillanceTrackerConfig& cfg) {
  // The camera (or replay) writes losslessly in lockstep and as a stream in real time.
  if (!cfg.image_qos_profile().empty()) return cfg.image_qos_profile();
  return lockstep_of(cfg) ? qos::kLossless : qos::kImageStream;
}

}  // namespace

std::string format_summary(const SurveillanceSummary& s) {
  std::ostringstream out;
  out << "argus-surveillance: " << s.frames << " frames tracked in " << fixed(s.elapsed_s, 1) << " s, "
      << s.tracks_created << " tracks created, " << s.tracks_confirmed << " confirmed (at most " << s.max_confirmed
      << " at once), " << s.intrusions << " intrusions, " << s.exits << " exits, " << s.bad_frames << " bad frames";
  if (s.dropped_frames > 0) out << ", " << s.dropped_frames << " frames dropped (the tracker fell behind)";
  out << "\n";
  return out.str();
}

SurveillanceNode::SurveillanceNode(const config::SurveillanceTrackerConfig& cfg, uint32_t domain,
                                   app::ShutdownSignal& shutdown)
    : cfg_(cfg),
      shutdown_(shutdown),
      lockstep_(lockstep_of(cfg)),
      // The core first: a bad parameter or a degenerate ground plane fails before any DDS entity.
      tracker_(params_of(cfg)),
      participant_(app::participant_options(cfg.dds(), domain, cfg.name())),
      status_(participant_, cfg.name(), cfg.dds().status_period_s()),
      // Lockstep: the master releases one frame at a time, but a deep queue costs nothing
      // there. Real time with a lossless camera (every frame wanted): up to 256 frames queue
      // behind a slow tracker (a debug or sanitizer build) before the oldest is dropped.
      // Otherwise a few frames, the oldest dropped (and counted) if the tracker lags.
      image_reader_(participant_, cfg.image_topic(), image_profile(cfg),
                    dds::ReaderOptions{lockstep_ ? 4096u : image_profile(cfg) == qos::kLossless ? 256u : 4u}),
      tracks_writer_(participant_, cfg.tracks_topic(), lockstep_ ? qos::kLossless : qos::kStateStream),
      event_writer_(participant_, cfg.zone_event_topic(), qos::kLossless),
      steps_(participant_, cfg.name(), lockstep_) {
  event_msg_.header().frame_id(cfg.ground_frame_id());
  std::ostringstream ground;
  if (tracker_.ground_map() != nullptr) {
    ground << cfg.ground_points_size() << " ground pairs (fit rms " << fixed(tracker_.ground_fit_rms_m(), 3)
           << " m), " << cfg.critical_areas_size() << " critical areas";
  } else {
    ground << "no ground plane (image tracks only)";
  }
  ARGUS_INFO("tracking '" << cfg.image_topic() << "' -> '" << cfg.tracks_topic() << "', '" << cfg.zone_event_topic()
                          << "'; " << ground.str() << "; " << (lockstep_ ? "lockstep" : "real time"));
  status_.set_state(msg::SERVICE_READY, "waiting for frames on '" + cfg.image_topic() + "'");
}

const std::string& SurveillanceNode::area_name(uint32_t id) const {
  static const std::string unknown;
  for (const auto& a : cfg_.critical_areas()) {
    if (a.id() == id) return a.name();
  }
  return unknown;
}

uint32_t SurveillanceNode::handle(const msg::Image& image, SurveillanceSummary& s) {
  const int64_t stamp = image.header().stamp_ns();
  std::string error;
  cv::Mat frame = convert::view(image, &error);
  if (!frame.empty() && image.encoding() == "rgb8") {
    cv::cvtColor(frame, bgr_, cv::COLOR_RGB2BGR);  // the core reads 3 channels as BGR
    frame = bgr_;
  }
  if (frame.empty()) {
    ++s.bad_frames;
    status_.add_input_error();
    ARGUS_WARN("frame " << image.header().seq() << " skipped: " << error);
    return 0;
  }
  const FrameResult& r = tracker_.step(frame, stamp);
  if (!r.frame_ok) {
    ++s.bad_frames;
    status_.add_input_error();
    ARGUS_WARN("frame " << image.header().seq() << " skipped: the tracker refuses a " << frame.cols << "x"
                        << frame.rows << " image of " << frame.channels() << " channels");
    return 0;
  }
  uint32_t n = 0;
  to_msg(r, tracks_msg_);
  tracks_msg_.header().stamp_ns(stamp);  // the frame's: consumers and the master match it
  tracks_msg_.header().seq(seq_++);
  tracks_msg_.header().frame_id(image.header().frame_id());
  if (tracks_writer_.write(tracks_msg_)) ++n;
  else ARGUS_WARN("the track list of frame " << image.header().seq() << " could not be written");
  for (const ZoneEvent& e : r.events) {
    to_msg(e, area_name(e.area_id), event_msg_);
    event_msg_.header().stamp_ns(stamp);
    event_msg_.header().seq(event_seq_++);
    if (event_writer_.write(event_msg_)) ++n;
    else ARGUS_ERROR("a zone event (track " << e.track_id << ", area " << e.area_id << ") could not be written");
    const bool intrusion = e.kind == ZoneEvent::Kind::kIntrusion;
    ++(intrusion ? s.intrusions : s.exits);
    ARGUS_INFO((intrusion ? "intrusion" : "exit") << ": track " << e.track_id << " " << (intrusion ? "in" : "out of")
                                                  << " area " << e.area_id << " '" << area_name(e.area_id) << "' at ("
                                                  << fixed(e.ground_m.x(), 2) << ", " << fixed(e.ground_m.y(), 2)
                                                  << ") m" << (e.track_deleted ? " (track ended)" : ""));
  }
  s.max_confirmed = std::max<uint64_t>(s.max_confirmed, tracks_msg_.confirmed());
  ++s.frames;
  status_.add_out(n);
  return n;
}

SurveillanceSummary SurveillanceNode::run() {
  SurveillanceSummary s;
  s.ground_fit_rms_m = tracker_.ground_fit_rms_m();
  const auto start = std::chrono::steady_clock::now();
  msg::Image image;
  bool running = false;
  // After the stop signal the frames already received are still tracked (a scenario stops
  // the tracker as soon as the camera has sent its last frame): nothing delivered is lost.
  bool draining = false;
  while (true) {
    if (shutdown_.requested() && !draining) {
      draining = true;
      ARGUS_DEBUG("stop signal: tracking the frames already received");
    }
    if (!image_reader_.take(image, nullptr, std::chrono::milliseconds(draining ? 0 : 50))) {
      if (draining) break;
      continue;
    }
    status_.add_in();
    if (!running) {
      status_.set_state(msg::SERVICE_RUNNING, "tracking");
      running = true;
    }
    uint32_t outputs = 0;
    try {
      outputs = handle(image, s);
    } catch (const cv::Exception& e) {
      // Design rule 5: an input OpenCV cannot process is a bad frame, not a crash.
      ++s.bad_frames;
      status_.add_input_error();
      ARGUS_WARN("frame " << image.header().seq() << " skipped: " << e.what());
    }
    steps_.done(image.header().stamp_ns(), outputs);  // also for a skipped frame: the master goes on
  }
  const Counters& c = tracker_.counters();
  s.tracks_created = c.tracks_created;
  s.tracks_confirmed = c.tracks_confirmed;
  s.dropped_frames = image_reader_.dropped() + image_reader_.lost();
  if (c.non_increasing_stamps > 0) ARGUS_WARN(c.non_increasing_stamps << " frames had a stamp not after the previous");
  if (c.stamp_gaps > 0) {
    ARGUS_WARN(c.stamp_gaps << " frames came more than tracker.max_stamp_gap_s after the previous (no prediction across)");
  }
  s.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  status_.set_state(msg::SERVICE_STOPPING, "stop signal");
  // Let reliable readers (the recorder) fetch the last outputs before the writers go away.
  (void)tracks_writer_.wait_for_acknowledgments(std::chrono::milliseconds(1000));
  (void)event_writer_.wait_for_acknowledgments(std::chrono::milliseconds(1000));
  return s;
}

}  // namespace argus::surveillance
