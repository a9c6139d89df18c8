#pragma once
// `argus experiment gaze` (issue 30): plaza worlds made from a seed for the surveillance
// scenario, and the table of what the binocular head did in each. Pure: no files, no DDS, no
// clock. The same seed and ranges give the same world on every machine (the draws come from a
// SplitMix64 stream, not from <random>'s distributions, whose results the standard leaves to
// the library).
//
// A trial's world is the deployment's plaza with its people replaced by:
// - the intruder (id 100, the world's target_id): walks in from one side of the critical area
//   (west, east, the far side, or straight across it), at 0.5-2.0 m/s, entering it 0.6-2.5 s
//   after the start, through a point inside it 3.5-7.5 m from the head, and on;
// - 0-6 people crossing the plaza outside the area (behind it, or beside it): the distractors
//   a fovea sees behind and next to the intruder;
// - sometimes a thin pillar between the head and the intruder's path, a second intruder who
//   enters the area 3-6 s after the start, from a side drawn anew (the head must stay on the
//   first), and a
//   change of the light the eyes see (camera_head's stereo_head.brightness_*).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "services/binocular_tracker/report/gaze_report.hpp"
#include "world.pb.h"

namespace argus::gaze::experiment {

/// Where the scenario is and what may vary. The defaults are deploy/surveillance's; the
/// command reads the area, the head and the duration from that deployment's configs.
struct TrialRanges {
  Eigen::Vector2d area_min_m{-5.0, -10.0};  ///< the critical area's bounding box
  Eigen::Vector2d area_max_m{6.0, -3.0};
  Eigen::Vector2d head_m{0.0, -12.0};       ///< the head's base on the ground
  Eigen::Vector2d walk_min_m{-17.0, -10.5}; ///< where people may walk (inside the walls)
  Eigen::Vector2d walk_max_m{17.0, 12.0};
  double duration_s = 9.0;                  ///< simulated time of a run
  double min_speed_mps = 0.5, max_speed_mps = 2.0;
  double min_entry_s = 0.6, max_entry_s = 2.5;  ///< when the intruder enters the area (it starts >= 1.2 m out)
  double min_depth_m = 3.5, max_depth_m = 7.5;  ///< its point inside the area, from the head
  uint32_t max_others = 6;
  double pillar_probability = 0.3;
  double second_intruder_probability = 0.3;
  double brightness_change_probability = 0.3;
};

enum class Approach { kWest, kEast, kFar, kAcross };
[[nodiscard]] const char* to_string(Approach a);

/// One generated trial: its world and what was drawn (for the table and the world file's header).
struct TrialSpec {
  uint64_t seed = 0;
  Approach approach = Approach::kWest;
  double speed_mps = 0.0;
  double entry_s = 0.0;           ///< the intruder's nominal entry into the area
  Eigen::Vector2d inner_m = Eigen::Vector2d::Zero();  ///< its point inside the area
  uint32_t others = 0;            ///< distractors crossing outside the area
  uint32_t pillars = 0;
  bool second_intruder = false;
  double brightness_change_s = -1.0;  ///< < 0: none
  double brightness_after = 1.0;
  config::WorldConfig world;      ///< the base with these people, pillars and seed
};

inline constexpr uint32_t kIntruderId = 100;
inline constexpr uint32_t kSecondIntruderId = 102;

/// The trial of `seed` on `base` (a PLAZA world: its size, walls and render settings are kept;
/// its people, random people and pillars are replaced). Throws argus::Error (usage) when the
/// base is not a plaza or the ranges leave no room (no point of the area at the depths asked).
[[nodiscard]] TrialSpec make_trial(const config::WorldConfig& base, const TrialRanges& ranges, uint64_t seed);

/// One line describing the draw: "west, 1.42 m/s, enters at 1.3 s, 3 others, pillar".
[[nodiscard]] std::string describe(const TrialSpec& t);

/// What one run gave, scored against the trial's world.
struct TrialResult {
  TrialSpec spec;
  bool ran = false;               ///< the launch ended normally and the recording was read
  std::string failure;            ///< why not (when !ran)
  report::GazeSummary summary;
  double first_intrusion_s = -1;
  /// The first gross saccade's duration, cue to settled [s] (< 0: none): the part of the
  /// fixation delay the head's speed sets (the simulated TRICLOPS: 180°/s, 1000°/s²).
  double first_saccade_s = -1;
  std::map<std::string, double> state_share;  ///< per state, the share of frames (0-1)
};

/// The targets of issue 30, per run.
struct TrialVerdict {
  bool fixated_in_time = false;   ///< fixated within 0.5 s of the first intrusion
  bool pursuit_ok = false;        ///< on-target error p95 <= 5 px and max <= 10 px
  bool losses_ok = false;         ///< at most one loss
  bool depth_ok = false;          ///< fixated, and depth error p95 <= 3 % (frames at 3-8 m; true without such frames)
  /// Accommodation: fixated, and the target in the lens' depth of field in >= 95 % of the focus
  /// frames (report::GazeSummary::focus_frames; true without such frames).
  bool focus_ok = false;
};
/// The share of a run's focus frames with the target in the depth of field (1 without any).
[[nodiscard]] double in_focus_share(const report::GazeSummary& s);
[[nodiscard]] TrialVerdict judge(const TrialResult& r);

/// The share of frames in each state of the log ("waiting", "saccade", ...).
[[nodiscard]] std::map<std::string, double> state_shares(const report::GazeLog& log);

/// From the first waiting → saccade transition to the saccade → fixation that ends it [s]; a
/// saccade that times out back to waiting starts the count anew at the next cue. -1 if none.
[[nodiscard]] double first_saccade_duration_s(const report::GazeLog& log);

/// The table as Markdown (one row per trial, then the pass rates of the targets) and as CSV.
[[nodiscard]] std::string format_table_markdown(const std::vector<TrialResult>& results);
[[nodiscard]] std::string format_table_csv(const std::vector<TrialResult>& results);

/// The sheet: each run's report picture, scaled to `tile_width_px`, under a caption with its
/// seed, draw and figures, `columns` to a row.
[[nodiscard]] cv::Mat draw_sheet(const std::vector<TrialResult>& results, const std::vector<cv::Mat>& pictures,
                                 int columns = 4, int tile_width_px = 480);

}  // namespace argus::gaze::experiment
