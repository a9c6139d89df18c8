#pragma once
// `argus report gaze`: what a recorded surveillance run's binocular head did, scored against
// the synthetic world's ground truth when the world is given. Pure (no files, no DDS): the
// command (services/argus/report_gaze_command.cpp) reads the recording into a GazeLog.
//
// Truth (with the world the run was rendered from): each tracking frame, the ray from the left
// eye through the pixel the correlation matched (principal point + measured error) is cast
// into the world at the frame's time. The match is ON the target when that ray first meets
// the person the head fixated (the one its left optical axis met when the gross saccade
// settled): the measured fixation error is then the error of a point of the target (the
// template may re-anchor on the body, seed 001 §2.2's correlation, so no single surface point
// is followed). The true depth D of eq. (21) is that hit point's distance from the baseline
// along the neck axis.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/world/world.hpp"

namespace argus::gaze::report {

/// One stereo frame of the run: the GazeStatus with the head state and the eyes' intrinsics of
/// its stamp (head_known / cameras_known false when the recording lacks them).
struct GazeFrame {
  int64_t stamp_ns = 0;
  std::string state;                 ///< "waiting", "saccade", ... (after the frame)
  bool transitioned = false;
  std::string previous_state, cause, detail;
  uint64_t track_id = 0;
  bool frame_ok = false;
  bool target_visible = false;
  Eigen::Vector2d left_error_px = Eigen::Vector2d::Zero();   ///< measured (NCC)
  Eigen::Vector2d right_error_px = Eigen::Vector2d::Zero();
  bool position_valid = false;
  Eigen::Vector3d target_world_m = Eigen::Vector3d::Zero();
  double depth_m = 0.0;
  bool ttc_valid = false;
  double time_to_contact_s = 0.0;
  double aperture_f_number = 0.0;
  double focus_dioptre = 0.0;
  bool cross_check_flagged = false;
  bool head_known = false;
  /// The lens as the head state has it (the status' focus and aperture are the commands).
  double lens_zoom_mm = 0.0, lens_focus_dioptre = 0.0, lens_f_number = 0.0;
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_right = Eigen::Isometry3d::Identity();
  bool cameras_known = false;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;  ///< both eyes share them
  int width_px = 0, height_px = 0;
};

struct GazeLog {
  std::vector<GazeFrame> frames;  ///< in stamp order
  uint64_t intrusions = 0;        ///< ZONE_INTRUSION events
  double first_intrusion_s = -1;  ///< [s], the stamps' own time base
  uint64_t commands = 0;          ///< HeadCommands recorded
  Eigen::Vector3d head_base_m = Eigen::Vector3d::Constant(std::nan(""));  ///< from the first eye poses
};

/// Per frame, the truth (when the world was given and the frame was tracking a visible target).
struct FrameTruth {
  bool known = false;        ///< the ray was cast (a person to compare with, head and camera known)
  bool on_target = false;    ///< it first met that person
  uint32_t person_id = 0;
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< where the ray met the world
  double depth_m = 0.0;      ///< of point_m, from the baseline along the neck axis
};

/// The circle of confusion [px] a target may be blurred by and still count as in focus: one
/// pixel, below which the sensor cannot tell.
inline constexpr double kFocusCirclePx = 1.0;
/// Focus is scored from this long after the fixation on [s] (the lens moves at 1.2 dpt/s).
inline constexpr double kFocusSettleS = 1.0;

struct GazeSummary {
  size_t frames = 0;
  size_t bad_frames = 0;
  double first_cue_s = -1;          ///< Waiting → Saccade
  double fixated_s = -1;            ///< first Fixation → Pursuit
  double fixation_delay_s = -1;     ///< fixated_s − first_intrusion_s (or − first_cue_s)
  size_t pursuit_frames = 0;        ///< Pursuit or Vergence
  double max_measured_error_px = 0; ///< worst |e| of either eye in pursuit (visible frames)
  double mean_measured_error_px = 0;
  bool truth = false;               ///< a world was given
  size_t truth_frames = 0;          ///< visible pursuit frames whose match was checked
  size_t off_target_frames = 0;     ///< of those, the match was not on the target person
  double max_on_target_error_px = 0;  ///< worst measured error of the on-target frames
  double mean_on_target_error_px = 0;
  double p95_on_target_error_px = 0;  ///< 95th percentile
  size_t losses = 0;                  ///< Fixation/Pursuit/Vergence → Waiting (the target lost)
  size_t reacquisitions = 0;          ///< Fixation/Pursuit/Vergence → Saccade (cross-check failed)
  size_t depth_frames = 0;          ///< on-target, with a depth and the true depth in [3, 8] m
  double max_depth_error = 0;       ///< relative
  double mean_depth_error = 0;
  double p95_depth_error = 0;
  /// Focus (the lens of common/world/thin_lens.hpp with the head state's zoom, aperture and
  /// focus, the pixel pitch zoom / fx): on-target pursuit frames from 1 s after the first
  /// fixation on (kFocusSettleS after fixated_s), whether the target point's distance along the left optical axis lies in the depth of
  /// field for a circle of confusion of kFocusCirclePx, and the focus error |1/s − 1/z| [dpt].
  size_t focus_frames = 0;
  size_t focus_in_field_frames = 0;
  double max_focus_error_dpt = 0;
  double p95_focus_error_dpt = 0;
  size_t transitions = 0;
  size_t cross_check_flags = 0;
  std::string final_state;
  std::vector<FrameTruth> per_frame;  ///< parallel to GazeLog::frames (empty without a world)
  uint32_t person_id = 0;             ///< the intruder, or the person the head fixated first (0: none)
  std::vector<Eigen::Vector2d> person_path_m;  ///< their ground position at every frame
};

/// The states as GazeFrame::state names them, in the order of the state plot (0 waiting ...
/// 5 vergence).
[[nodiscard]] const std::vector<std::string>& state_names();

/// Scores the log; `world` null = no truth. `intruder_id`: the person the head should be on
/// (the world config's target_id); 0: the one under the first match after each gross
/// saccade (a match on anyone else, or a first match on nobody, is off target). Times in the
/// stamps' own base.
[[nodiscard]] GazeSummary summarize(const GazeLog& log, const world::World* world, uint32_t intruder_id = 0);

/// The printed summary: first line "result: fixated" or "result: not fixated", then the
/// numbers (`fixated_s:`, `fixation_delay_s:`, `max_true_error_px:`, `max_depth_error:` ...)
/// and the state transitions with their causes.
[[nodiscard]] std::string format_summary(const GazeSummary& s, const GazeLog& log);

/// The picture: the target's ground track (truth) and the head's estimate on the plaza, the
/// fixation error over time (measured and true), the depth (estimated and true) and the
/// states along the time axis.
[[nodiscard]] cv::Mat draw_report(const GazeLog& log, const GazeSummary& s);

}  // namespace argus::gaze::report
