#pragma once
// argus-surveillance's DDS node: the thin shell around services/surveillance_tracker/core
// (seed 001 §2.1). Per wide-camera frame (the one trigger topic):
//
//   camera/image ─► SurveillanceTracker::step ─┬─► surveillance/tracks      (stamp = the frame's)
//                                               ├─► surveillance/zone_event (each event, idem)
//                                               └─► system/step_done        (LOCKSTEP)
//
// A frame that cannot be decoded (bad encoding, short data) or that the core refuses is
// counted, reported on the status topic and skipped (no TrackList), never a crash; in
// lockstep it is still answered with a StepDone so that the clock master goes on.

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "common/app/shutdown.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/step_reporter.hpp"
#include "common/dds/writer.hpp"
#include "services/surveillance_tracker/config.hpp"
#include "services/surveillance_tracker/core/surveillance.hpp"
#include "services/surveillance_tracker/wire.hpp"

namespace argus::surveillance {

struct SurveillanceSummary {
  uint64_t frames = 0;            ///< frames tracked (a TrackList published for each)
  uint64_t bad_frames = 0;        ///< undecodable or refused by the core (skipped)
  uint64_t tracks_created = 0;
  uint64_t tracks_confirmed = 0;  ///< tracks that reached confirmed
  uint64_t max_confirmed = 0;     ///< most confirmed tracks in one frame
  uint64_t intrusions = 0;
  uint64_t exits = 0;
  uint64_t dropped_frames = 0;    ///< frames the reader's queue dropped (REALTIME only)
  double ground_fit_rms_m = 0;
  double elapsed_s = 0;
};
[[nodiscard]] std::string format_summary(const SurveillanceSummary& s);

class SurveillanceNode {
 public:
  /// Throws argus::Error (usage) on parameters the core refuses (see check_config).
  SurveillanceNode(const config::SurveillanceTrackerConfig& cfg, uint32_t domain, app::ShutdownSignal& shutdown);
  SurveillanceSummary run();

 private:
  /// Tracks one frame and publishes its outputs; returns the messages published.
  uint32_t handle(const msg::Image& image, SurveillanceSummary& s);
  [[nodiscard]] const std::string& area_name(uint32_t id) const;

  config::SurveillanceTrackerConfig cfg_;
  app::ShutdownSignal& shutdown_;
  bool lockstep_;
  SurveillanceTracker tracker_;
  dds::Participant participant_;
  dds::StatusPublisher status_;
  dds::Reader<msg::ImagePubSubType> image_reader_;
  dds::Writer<msg::TrackListPubSubType> tracks_writer_;
  dds::Writer<msg::ZoneEventPubSubType> event_writer_;
  dds::StepReporter steps_;
  msg::TrackList tracks_msg_;
  msg::ZoneEvent event_msg_;
  cv::Mat bgr_;  // rgb8 frames converted here (reused: no allocation per frame)
  uint64_t seq_ = 0;
  uint64_t event_seq_ = 0;
};

}  // namespace argus::surveillance
