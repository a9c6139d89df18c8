#pragma once
// argus-gaze's DDS node: the thin shell around services/binocular_tracker/core (seed 001
// §2.2-2.4, §3). Per stereo frame — the left and right images, their CameraInfo and the
// HeadState they were rendered from, all of one stamp (exact-stamp join, DESIGN.md §3):
//
//   surveillance/tracks + zone_event ─► intruder cues ─┐
//   head/left|right/image + camera_info, head/state ───┴► GazeTracker::step ─┬─► head/command (each 10 ms
//                                                                             │    command, stamped for when
//                                                                             │    it applies)
//                                                                             ├─► gaze/status
//                                                                             ├─► gaze/fovea
//                                                                             └─► system/step_done (LOCKSTEP)
//
// Cues: a track is an intruder from its ZONE_INTRUSION to its ZONE_EXIT. Each frame the node
// cues the tracker with the intruder it already follows (else the earliest intruder) at the
// TrackList of the frame's stamp. In LOCKSTEP a frame waits for that TrackList and for the
// ZoneEvents it announces (TrackList.zone_events), so the same inputs give the same commands;
// a part that never comes (a frame the camera or the tracker could not handle) is given up
// after sync_timeout_s: the frame goes on without it (counted).
//
// Bad input — an undecodable image, a NaN head state, a zero focal length — is counted and
// answered with the last command again (stamped for this frame: the lockstep master waits for
// one; the plant holds where it was going), never a crash.

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "argus/msg/gazePubSubTypes.h"
#include "argus/msg/headPubSubTypes.h"
#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "common/app/shutdown.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/step_reporter.hpp"
#include "common/dds/writer.hpp"
#include "services/binocular_tracker/config.hpp"
#include "services/binocular_tracker/core/gaze_tracker.hpp"

namespace argus::gaze {

struct GazeSummary {
  uint64_t frames = 0;           ///< stereo frames handled (a GazeStatus published for each)
  uint64_t bad_frames = 0;       ///< refused input (undecodable image, bad head state or intrinsics)
  uint64_t incomplete = 0;       ///< frames given up or gone on without a part (sync_timeout_s)
  uint64_t dropped = 0;          ///< REALTIME: older complete frames skipped for a newer one
  uint64_t commands = 0;         ///< HeadCommands published
  uint64_t transitions = 0;
  uint64_t intrusions = 0;       ///< ZONE_INTRUSION events seen
  uint64_t unknown_intruders = 0;  ///< intrusions naming a track not in their stamp's track list (ignored)
  double first_cue_s = -1;       ///< stamp of the first frame with an intruder [s]
  double first_fixation_s = -1;  ///< stamp of the first Fixation → Pursuit [s]
  double last_depth_m = 0;
  std::string final_state;
  GazeTrackerCounters counters;
  double elapsed_s = 0;
};
[[nodiscard]] std::string format_summary(const GazeSummary& s);

class GazeNode {
 public:
  /// Throws argus::Error (usage) on parameters the core refuses (see check_config).
  GazeNode(const config::BinocularTrackerConfig& cfg, uint32_t domain, app::ShutdownSignal& shutdown);
  GazeSummary run();

 private:
  struct Parts {
    std::optional<msg::Image> left, right;
    std::optional<msg::CameraInfo> left_info, right_info;
    std::optional<msg::HeadState> head;
    std::chrono::steady_clock::time_point first_seen;
    [[nodiscard]] bool complete() const { return left && right && left_info && right_info && head; }
  };

  /// The join entry of `stamp`, made (and its first-seen time taken) when new.
  Parts& parts_of(int64_t stamp);
  /// Moves every sample that has arrived into the join tables; true if any did.
  bool drain();
  /// The TrackList of `stamp` and all the ZoneEvents it announces are in (or no cues configured).
  [[nodiscard]] bool cues_ready(int64_t stamp) const;
  /// Cues the tracker from the intruders at `stamp` (events up to it applied first).
  void cue(int64_t stamp, GazeSummary& s);
  /// One stereo frame: step, publish; returns the messages published.
  uint32_t handle(int64_t stamp, Parts& parts, GazeSummary& s);
  /// Checks once that this config's head geometry gives the eye poses of the simulated head.
  void check_geometry(const msg::HeadState& head);
  uint32_t publish_commands(const std::vector<TimedHeadCommand>& commands, int64_t stamp, GazeSummary& s);
  bool fovea_image(const GazeOutput& out, cv::Mat& side_by_side) const;

  config::BinocularTrackerConfig cfg_;
  app::ShutdownSignal& shutdown_;
  bool lockstep_;
  bool cues_configured_;
  GazeTracker tracker_;
  dds::Participant participant_;
  dds::StatusPublisher status_;
  dds::Reader<msg::ImagePubSubType> left_reader_;
  dds::Reader<msg::ImagePubSubType> right_reader_;
  dds::Reader<msg::CameraInfoPubSubType> left_info_reader_;
  dds::Reader<msg::CameraInfoPubSubType> right_info_reader_;
  dds::Reader<msg::HeadStatePubSubType> head_reader_;
  std::unique_ptr<dds::Reader<msg::TrackListPubSubType>> tracks_reader_;
  std::unique_ptr<dds::Reader<msg::ZoneEventPubSubType>> events_reader_;
  dds::Writer<msg::HeadCommandPubSubType> command_writer_;
  dds::Writer<msg::GazeStatusPubSubType> status_writer_;
  std::unique_ptr<dds::Writer<msg::ImagePubSubType>> fovea_writer_;
  dds::StepReporter steps_;

  std::map<int64_t, Parts> pending_;
  std::map<int64_t, msg::TrackList> tracks_;
  std::map<int64_t, std::vector<msg::ZoneEvent>> events_;
  /// Open intrusions: track id → stamp of its intrusion (the earliest is cued first).
  std::map<uint64_t, int64_t> intruders_;
  std::optional<msg::TrackList> latest_tracks_;  // REALTIME: the latest, whatever its stamp
  int64_t last_stamp_ = -1;
  bool geometry_checked_ = false;
  std::optional<TimedHeadCommand> last_command_;
  msg::HeadCommand command_msg_;
  msg::GazeStatus status_msg_;
  msg::Image fovea_msg_;
  cv::Mat left_bgr_, right_bgr_, fovea_;
  uint64_t command_seq_ = 0;
  uint64_t status_seq_ = 0;
};

}  // namespace argus::gaze
