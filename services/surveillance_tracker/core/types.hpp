#pragma once
// Per-frame outputs of the surveillance tracker core. Image quantities are in INPUT pixels
// (x right, y down, pixel centres at integers); ground quantities in the ground frame of the
// homography [m].

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "common/vision/blobs.hpp"

namespace argus::surveillance {

enum class TrackState : uint8_t {
  kTentative = 0,  ///< born from an unassigned blob, fewer than confirm_hits hits
  kConfirmed = 1,  ///< confirmed; may be coasting (misses > 0) up to lost_after_misses
  kLost = 2,       ///< confirmed once, no blob for lost_after_misses frames; predicted only
};

[[nodiscard]] const char* to_string(TrackState state);

struct Track {
  uint64_t id = 0;  ///< >= 1, monotonic over the tracker's life, never reused
  TrackState state = TrackState::kTentative;
  cv::Rect2d box_px;                 ///< blob box, moved with the filter while coasting
  Eigen::Vector2d centroid_px = Eigen::Vector2d::Zero();           ///< α-β filtered
  Eigen::Vector2d bottom_px = Eigen::Vector2d::Zero();             ///< foot point (seed 001 §2.1)
  Eigen::Vector2d velocity_px_per_s = Eigen::Vector2d::Zero();     ///< α-β image velocity
  bool has_ground = false;  ///< false without a ground map or if bottom_px is above the horizon
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();              ///< α-β filtered
  Eigen::Vector2d ground_velocity_mps = Eigen::Vector2d::Zero();
  uint32_t hits = 0;         ///< frames with an assigned blob
  uint32_t misses = 0;       ///< consecutive frames without one
  uint32_t age_frames = 0;   ///< frames since birth (0 on the birth frame)
  int32_t blob_index = -1;   ///< index into FrameResult::blobs of this frame's blob, -1: none
  uint32_t moving_hits = 0;  ///< hits on a blob whose pixels changed (not a ghost)
  uint32_t still_hits = 0;   ///< consecutive hits on blobs whose pixels did not change
  bool in_group = false;     ///< predicted inside an occlusion group's blob this frame
};

struct ZoneEvent {
  enum class Kind : uint8_t {
    kIntrusion = 0,  ///< a confirmed track entered the area (inertia_frames inside)
    kExit = 1,       ///< it left (inertia_frames outside), or its track was deleted
  };
  Kind kind = Kind::kIntrusion;
  uint32_t area_id = 0;
  uint64_t track_id = 0;
  int64_t stamp_ns = 0;
  bool track_deleted = false;  ///< kExit because the track ended, not because it walked out
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d ground_velocity_mps = Eigen::Vector2d::Zero();
};

struct FrameResult {
  int64_t stamp_ns = 0;
  uint64_t frame_index = 0;       ///< frames given to step() so far, this one is 0-based
  bool frame_ok = false;          ///< false: the frame was rejected (see the counters)
  std::vector<vision::Blob> blobs;  ///< this frame's detections, input pixels
  std::vector<Track> tracks;        ///< all live tracks, in id order
  std::vector<ZoneEvent> events;    ///< raised on this frame
};

/// Counters of input the core refused or repaired (design rule 5: count, report, go on).
struct Counters {
  uint64_t frames = 0;
  uint64_t rejected_frames = 0;      ///< empty, wrong depth or channel count
  uint64_t size_changes = 0;         ///< the detector restarted on a new image size
  uint64_t non_increasing_stamps = 0;  ///< dt <= 0: taken as 0 (no prediction), dt counts from it
  uint64_t stamp_gaps = 0;           ///< dt > max_stamp_gap_s: taken as 0 (no prediction)
  uint64_t tracks_created = 0;
  uint64_t tracks_confirmed = 0;
  uint64_t tracks_deleted = 0;
};

}  // namespace argus::surveillance
