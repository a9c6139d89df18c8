#pragma once
// What a recorded surveillance run did (`argus report tracks`): a summary of the tracks and
// critical-area events, and the pictures a person wants: camera frames with the tracks, ids,
// trails and critical areas drawn (one frame for a video, a grid of them for a contact
// sheet), and a plot of the ground tracks with the areas. Pure: the caller reads the
// recording into a TracksLog and hands in the frames; nothing here touches DDS or files
// (except write_png in common/viz, used by the caller).

#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/estimation/homography.hpp"
#include "services/surveillance_tracker/core/types.hpp"
#include "services/surveillance_tracker/core/zones.hpp"

namespace argus::surveillance::report {

/// One TrackList of the recording.
struct FrameTracks {
  int64_t stamp_ns = 0;             ///< the camera frame's (exact-stamp match with its image)
  uint64_t frame_index = 0;
  uint32_t blobs = 0;
  std::vector<Track> tracks;        ///< in id order (blob_index unknown: -1)
};

struct ZoneEventRecord {
  ZoneEvent event;                  ///< stamp_ns = the frame's that raised it
  std::string area_name;
};

/// Everything the report needs, in recorded order.
struct TracksLog {
  std::vector<FrameTracks> frames;
  std::vector<ZoneEventRecord> events;
};

struct TrackSpan {
  uint64_t id = 0;
  uint64_t first_frame = 0, last_frame = 0;  ///< frame_index of the first and last confirmed frame
  uint32_t confirmed_frames = 0;             ///< frames in which it was confirmed
};

struct TracksSummary {
  uint64_t frames = 0;
  double duration_s = 0;                ///< first to last frame stamp
  uint64_t track_ids = 0;               ///< every id seen (tentative ones included)
  uint64_t confirmed_ids = 0;           ///< ids confirmed at least once
  uint64_t long_lived_ids = 0;          ///< confirmed in >= long_lived_frames frames
  uint32_t long_lived_frames = 30;
  uint64_t max_confirmed_at_once = 0;
  double mean_confirmed_frames_per_id = 0;
  TrackSpan longest;                    ///< the confirmed track of the longest span
  uint64_t intrusions = 0, exits = 0;
  uint64_t frames_with_gaps = 0;        ///< frame_index jumps (frames the tracker never saw)
};

[[nodiscard]] TracksSummary summarize(const TracksLog& log, uint32_t long_lived_frames = 30);

/// The summary as text: `frames: N`, `duration_s: X`, `confirmed_ids: N`, ..., then one line
/// per zone event. Fixed precision: the same log gives the same text.
[[nodiscard]] std::string format_summary(const TracksSummary& s, const TracksLog& log);

/// The critical areas and the ground map of the run's tracker config, to draw the areas into
/// the camera frames. Absent: no areas drawn.
struct GroundOverlay {
  estimation::GroundPlaneMap map;
  std::vector<CriticalArea> areas;
};

/// A stable, well-separated BGR colour for a track id.
[[nodiscard]] cv::Scalar id_colour(uint64_t id);

struct FrameDrawOptions {
  uint32_t trail_frames = 20;  ///< centroid trail of the last N frames of each confirmed track
  bool tentative = true;       ///< draw tentative tracks too (thin, grey)
};

/// The frame (mono8 or BGR 8-bit) as BGR with the tracks of log.frames[frame_pos] drawn: box,
/// id, foot point, trail; lost tracks dashed; the critical areas (red when a track is inside
/// one by the log's events) and a caption with the frame index and time. Throws
/// argus::Error (usage) for an empty frame or frame_pos out of range.
[[nodiscard]] cv::Mat draw_frame(const cv::Mat& frame, const TracksLog& log, size_t frame_pos,
                                 const std::optional<GroundOverlay>& overlay, const FrameDrawOptions& options = {});

/// `count` positions into log.frames spread evenly over the frames that have a confirmed
/// track (all frames when none has); fewer when the log is shorter. Ascending.
[[nodiscard]] std::vector<size_t> contact_sheet_frames(const TracksLog& log, size_t count);

/// The tiles (all of one size) in a grid of `columns`, each scaled to tile_width_px wide.
[[nodiscard]] cv::Mat contact_sheet(const std::vector<cv::Mat>& tiles, int columns, int tile_width_px);

/// The ground tracks (ground_m of every confirmed track over time, one colour per id, its id at
/// the end) with the critical areas, as a plot image. Empty Mat when no track has a ground
/// position (no ground plane in the tracker's config).
[[nodiscard]] cv::Mat draw_ground_tracks(const TracksLog& log, const std::vector<CriticalArea>& areas,
                                         int width_px = 960, int height_px = 720);

}  // namespace argus::surveillance::report
