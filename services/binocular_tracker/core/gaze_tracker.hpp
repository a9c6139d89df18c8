#pragma once
// GazeTracker: the per-stereo-frame orchestrator of the binocular tracker (seed 001 §2.2-2.4,
// §3), the one object the argus-gaze node calls. Pure: no DDS, no clock, no I/O; time comes
// from the stamps of the frames and cues.
//
// Per frame (step()):
//   1. the images are checked and turned grey; bad input is counted and answered without
//      commands (the node keeps the last ones, see GazeOutput::commands);
//   2. no vision in (µ)Saccade (seed 001 §2.2, §2.4): only saccade_complete() is checked;
//   3. in Fixation, Pursuit and Vergence: the NCC of fixation.hpp finds the target template in
//      both eyes (every frame: the fixation error of each eye is published every frame); the
//      single-motion flow with the head-induced motion removed (pursuit.hpp, eqs. (10)-(18))
//      gives q' in each eye from the last three post-saccade frames; the two Kalman filters of
//      PursuitController are updated at the stamp of the middle frame (the flow over frames
//      t−2, t−1, t measures the motion at t−1);
//   4. depth by triangulation of the NCC-corrected vergence angles (eqs. (21)-(22)), the target
//      3D point (head base and world), time-to-contact (eq. (5)), the cross-check (§2.1);
//   5. the state machine (gaze_state.hpp) and the action of its transition;
//   6. the commands for the 10 ms stamps of the coming frame interval (below), the lens targets,
//      the status and the foveal crops.
//
// Choices the seed leaves open (each is a field of GazeTrackerParams where it has a number):
//  - Commands every 10 ms while frames come every 40 ms: step() returns every command whose
//    stamp k·command_period_ns lies in [frame stamp, frame stamp + frame_period_ns): the node
//    sends each when its clock reaches the stamp (lockstep: the head plant applies each at its
//    stamp). The pursuit commands differ by the Kalman prediction to their own stamp,
//    X_{m|k} = F(t_m − t_k) X_{k|k} (seed 001 §2.3).
//  - The template: the centred template_px square of the LEFT eye at the end of the gross
//    saccade (the saccade has put the target there). Each frame it is searched in both eyes,
//    so that both find the same surface point (the horizontal difference is the disparity that
//    the vergence and the depth use). It is re-cut from the left eye at its match when the
//    match score falls below template_refresh_score (the walker's view changes slowly).
//  - Fixation state: the neck runs V + K_fix·Δ with the larger fixation gain (seed: "fine
//    fixation adjustment"), V from the pursuit filters once they have a measurement, before that
//    from the target's predicted world velocity (the cue or the 3D α-β track) projected into the
//    eyes: the head leaves the saccade already moving with the target. Vergence: position term
//    on the NCC disparity every frame. Pursuit and Vergence: PursuitController's V + K_p·Δ
//    (pursuit.hpp) for pan and tilt; vergence from eq. (9) on the filtered flow disparity plus
//    the correlation correction, applied on every correlation_every_n_frames-th frame only
//    (seed 001 §2.3: "every 10th frame"), with the gain scaled by N so that the mean gain is
//    VergenceParams::position_gain_per_s. Pursuit and Vergence issue the same command law (the
//    seed runs the processes in parallel); the state says whether the target is off the horopter.
//  - Depth and the 3D point use the NCC of every frame (the correlation is cheap on a 64 px
//    fovea); the vergence correction is what the seed limits to every 10th frame.
//  - Kalman prediction across a saccade (seed 001 §2.4): the image-velocity filters cannot say
//    where the target is in space, so the target's world ground position is tracked by the α-β
//    filter of argus_estimation (seed 001 §2.1's filter) fed with the triangulated points; a
//    µsaccade aims at its prediction, led by its velocity (saccade.hpp). The image-velocity
//    filters are kept across a µsaccade (the target's own image motion barely changes) and
//    reset after a gross saccade.
//  - One lens for both eyes (the head plant has one LensState): focus on the mean of the two
//    focus settings of auto_focus() (eq. (22) distances), zoom fixed at zoom_mm in every state
//    (seed 001 §3.3: "the zoom motor setting ... considered fixed during the smooth-pursuit");
//    the aperture climber gets the grey variance of the central aperture_roi_fraction of the
//    left image each frame the lens has reached its last aperture target (on the whole image
//    it brightened the background until the walker saturated, measured in the closed loop).
//  - The cue: the latest cue() of the tracked id (any id in Waiting). "Cued" in Waiting when a
//    cue is at most cue_max_age_s old at the frame stamp; the saccade aims at the cue's ground
//    position extrapolated to the frame stamp by its velocity. The cross-check uses a cue whose
//    stamp equals the frame stamp (DESIGN §4.3: matched by exact stamp).
//  - Visible: the NCC found the template in both eyes (score >= FixationParams::min_score).

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/estimation/alpha_beta.hpp"
#include "common/kinematics/pan_tilt_head.hpp"
#include "services/binocular_tracker/core/cross_check.hpp"
#include "services/binocular_tracker/core/gaze_state.hpp"
#include "services/binocular_tracker/core/lens.hpp"
#include "services/binocular_tracker/core/params.hpp"
#include "services/binocular_tracker/core/pursuit.hpp"
#include "services/binocular_tracker/core/saccade.hpp"
#include "services/vehicle_dynamics/core/head_plant.hpp"

namespace argus::gaze {

struct GazeTrackerParams {
  /// Nominal interval between stereo frames [ns] (the commands of one step cover it). Default:
  /// 25 Hz, seed 001 §3 ("25 images per second"). > 0, a multiple of the command period.
  int64_t frame_period_ns = 40'000'000;
  /// Zoom [mm] held in every state (seed 001 §3.3). Chosen: 25 mm, f = 909 px on a 320 px wide
  /// 8.8 mm sensor: 1 px of disparity is 3 % of depth at 8 m (the depth target).
  /// Inside the plant's zoom range.
  double zoom_mm = 25.0;
  /// Neck position gain in the Fixation state [1/s] (pan and tilt). Chosen: 10/s, a quarter of
  /// the 25 Hz frame rate: the error halves in about 70 ms. >= 0.
  double fixation_position_gain_per_s = 10.0;
  /// Vergence position gain in the Fixation state [1/s]. Chosen as the neck's. >= 0.
  double fixation_vergence_gain_per_s = 10.0;
  /// The template is re-cut from the left eye when its best NCC score falls below this.
  /// Chosen: 0.9. In (FixationParams::min_score, 1].
  double template_refresh_score = 0.9;
  /// Stereo consistency of the two NCC matches, else the target counts as not seen (a pillar
  /// matched in one eye): vertical disparity |e_l,y − e_r,y| at most max_vertical_disparity_px
  /// (the eyes share the tilt: a point has no vertical disparity near the centre) and the
  /// target's vergence (f times the sum of the two rays' vergence angles, target_vergence: the
  /// image disparity with the eyes' own vergence motion taken out) within
  /// max_disparity_jump_px of the last accepted one, times 1 + the pairs refused since (the
  /// reference ages). Chosen: 3 px and 4 px (a walker at 3 m approaching at 1.5 m/s changes it
  /// by < 1 px per frame). > 0.
  double max_vertical_disparity_px = 3.0;
  double max_disparity_jump_px = 4.0;
  /// Check of the flow against the correlation: the target's own image velocity is also
  /// q'_ncc = ė − p (the NCC error's rate over the same three frames, less the head-induced
  /// motion p). A flow further than this [px/s] from it means the fovea holds more than the
  /// target (background beside a narrow walker: the flow reads the mixture): vertically per
  /// eye, and horizontally on the flow disparity (what the vergence follows) and on the two
  /// eyes' mean (what the pan follows), the flow's value is replaced by the correlation's.
  /// Where the flow has no estimate, q'_ncc is used. Measured: the flow read −12 px/s while
  /// the walker drifted down at +70 px/s, and the head tilted away from it until it was lost.
  /// Chosen: 40 px/s (the NCC rate's own noise is about 12 px/s: 1 px over 2 frames). > 0.
  double flow_check_px_s = 40.0;
  /// The target's width [m] (a person's), for the acquisition after a gross saccade: moved
  /// columns up to twice its image width apart are one target (FixationParams::acquire_*;
  /// twice: a person seen obliquely shows its depth too, measured 63 px for 50 px of width).
  /// Chosen: 0.5 m, the renderer's person. > 0.
  double target_width_m = 0.5;
  /// A cue older than this at the frame stamp does not start a saccade [s]. Chosen: 0.5 s. > 0.
  double cue_max_age_s = 0.5;
  /// α-β gains of the world track of the target (x, y ground position [m]), one update per
  /// frame. Chosen: α 0.5, β 0.1 (smooth velocity for the µsaccade lead).
  estimation::AlphaBetaParams world_track{.alpha = 0.5, .beta = 0.1};
  /// The aperture climber is fed when the lens is within this of its aperture target
  /// [f-number]. Chosen: 2 plant quanta. > 0.
  double aperture_reached_tolerance = 0.001;
  /// The aperture climber's variance is taken on the central region of this fraction of the
  /// image width and height. The seed says "the grey level image variance"; the whole image
  /// lets a bright background win over a saturated target, so chosen: 0.5. In (0, 1].
  double aperture_roi_fraction = 0.5;
  /// While the target is tracked (Fixation, Pursuit, Vergence) the aperture climber takes a
  /// step only on every n-th frame (0: never while tracking); it climbs every frame in
  /// Waiting and never during a (µ)saccade. Chosen: 10, the vergence correction's cadence
  /// (seed 001 §2.3): one flow measurement in ten is skipped. >= 0.
  int aperture_tracking_every_n_frames = 10;
  /// ... and by at most this much [f-number] per step (the climber's own first steps, 1.85,
  /// change the light several-fold and saturate the target). Chosen: 0.3 (±15 % light at
  /// f/4). > 0.
  double aperture_tracking_max_step = 0.3;
  /// Side [px] of the foveal crops in the output. Chosen: 64 px, the flow's fovea. >= 8.
  int fovea_crop_px = 64;
};

void validate(const GazeTrackerParams& p);

/// Everything the tracker is built from: the algorithm parameters, the head (its geometry in
/// the world and the plant's limits) and the lens calibration (eq. (20) D = BP(foc, zoom),
/// focus in the plant's unit [dpt], zoom [mm], D [m]; fitted from the config's table).
struct GazeTrackerSetup {
  GazeParams gaze;
  GazeTrackerParams tracker;
  kinematics::PanTiltHeadGeometry geometry;
  dynamics::HeadParams head = dynamics::triclops_head_params();
  BivariatePolynomial focus_depth_model;
};

/// Pinhole intrinsics of one eye's image [px] (the CameraInfo of the frame).
struct EyeIntrinsics {
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
};

/// An intruder from the surveillance tracker (common 2D world frame = world x, y) [m, m/s].
struct IntruderCue {
  uint32_t track_id = 0;
  int64_t stamp_ns = 0;
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d ground_velocity_mps = Eigen::Vector2d::Zero();
  /// The tracker's other tracks of the same stamp: id and ground position [m]. The tracker
  /// often has one person as several tracks (their parts, a fragment left where they stood):
  /// when the followed one disagrees with the head's target and one of these agrees, that one
  /// is followed instead of a new saccade to the first (seed 001 §2.1's cross-check).
  std::vector<std::pair<uint32_t, Eigen::Vector2d>> others;
};

/// One stereo frame: both images rendered (or taken) from `head` at `stamp_ns`.
struct StereoFrame {
  int64_t stamp_ns = 0;
  cv::Mat left;   ///< 8U/16U/32F, 1, 3 or 4 channels (image_check.hpp)
  cv::Mat right;
  dynamics::HeadState head;
  EyeIntrinsics left_camera;
  EyeIntrinsics right_camera;
};

struct TimedHeadCommand {
  int64_t stamp_ns = 0;  ///< send (apply) at this stamp
  dynamics::HeadCommand command;
};

struct GazeStatus {
  int64_t stamp_ns = 0;
  GazeState state = GazeState::kWaiting;
  uint32_t track_id = 0;          ///< the cue's track id (0: none yet)
  bool frame_ok = false;          ///< false: bad input, nothing below is valid
  bool target_visible = false;    ///< NCC found the target in both eyes
  Eigen::Vector2d left_error_px = Eigen::Vector2d::Zero();   ///< target − image centre [px]
  Eigen::Vector2d right_error_px = Eigen::Vector2d::Zero();
  double left_score = 0.0;        ///< NCC scores
  double right_score = 0.0;
  bool flow_valid = false;        ///< q' measured in both eyes this frame (flow, or the correlation's rate)
  /// q' = q − p of this frame's flow (pursuit.hpp) [px/s], 0 where not measured.
  Eigen::Vector2d left_flow_px_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d right_flow_px_s = Eigen::Vector2d::Zero();
  /// The pursuit filters' velocity at the frame stamp [px/s].
  Eigen::Vector2d left_filtered_px_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d right_filtered_px_s = Eigen::Vector2d::Zero();
  bool position_valid = false;    ///< the 3D point, depth and focus below are valid
  Eigen::Vector3d target_base_m = Eigen::Vector3d::Zero();   ///< head base frame [m]
  Eigen::Vector3d target_world_m = Eigen::Vector3d::Zero();  ///< world frame [m]
  double depth_m = 0.0;           ///< D of eq. (21), from the baseline [m]
  bool ttc_valid = false;
  double time_to_contact_s = 0.0; ///< eq. (5); > 0 approaching
  double flow_disparity_x_px_s = 0.0;  ///< Δv_x of the filters [px/s]
  double alpha_rad = 0.0;         ///< view angle of §2.4 (0 unless visible)
  double focus_dioptre = 0.0;     ///< lens targets sent
  double zoom_mm = 0.0;
  double aperture_f_number = 0.0;
  bool cross_checked = false;     ///< a cue of this stamp was compared
  double cross_check_distance_m = 0.0;
  bool cross_check_flagged = false;
};

struct GazeOutput {
  /// Commands for the stamps k·command_period_ns in [stamp, stamp + frame_period_ns), in
  /// order. Empty for a bad frame (the node then keeps sending nothing new; the plant holds
  /// the last command).
  std::vector<TimedHeadCommand> commands;
  GazeStatus status;
  std::optional<GazeTransition> transition;  ///< this frame's transition, with its cause
  cv::Mat left_fovea;   ///< fovea_crop_px square around the target in each eye (copies of the
  cv::Mat right_fovea;  ///< input images, clipped at the border); empty unless visible
};

struct GazeTrackerCounters {
  uint64_t frames = 0;
  uint64_t bad_frames = 0;     ///< rejected input (image, head state or intrinsics)
  uint64_t cues = 0;
  uint64_t ignored_cues = 0;   ///< other track ids while tracking, non-finite cues
  uint64_t flow_failures = 0;  ///< per eye, frames where the flow had no estimate
  uint64_t template_refreshes = 0;
  uint64_t inconsistent_matches = 0;  ///< NCC matches rejected by the stereo consistency check
  uint64_t exposure_changes = 0;      ///< flow measurements skipped across an aperture change
  uint64_t flow_overruled = 0;        ///< flow measurements with a part replaced by the correlation's rate
  uint64_t acquired_by_motion = 0;    ///< gross saccades whose template was cut where the target moved
  uint64_t acquired_at_centre = 0;    ///< ... cut at the centre (nothing moved, or the target was there)
  uint64_t track_handovers = 0;       ///< the followed track changed to another that agreed with the head
};

class GazeTracker {
 public:
  /// Throws argus::Error (usage) for invalid params (validate of every part).
  explicit GazeTracker(const GazeTrackerSetup& setup);

  /// An intruder cue (ZoneEvent / track of the surveillance tracker).
  void cue(const IntruderCue& cue);

  /// One stereo frame.
  GazeOutput step(const StereoFrame& frame);

  [[nodiscard]] GazeState state() const { return machine_.state(); }
  [[nodiscard]] const GazeTrackerCounters& counters() const { return counters_; }
  [[nodiscard]] const GazeTrackerSetup& setup() const { return setup_; }

 private:
  struct EyeFrame {
    int64_t stamp_ns = 0;
    cv::Mat left, right;  ///< grey CV_8U
    dynamics::HeadState head;
    bool errors_valid = false;  ///< the NCC errors of this frame (for flow_check_px_s)
    Eigen::Vector2d left_error = Eigen::Vector2d::Zero(), right_error = Eigen::Vector2d::Zero();
  };

  void reset_vision(bool keep_filters);
  void start_saccade(const SaccadePlan& plan, const dynamics::HeadState& head);
  [[nodiscard]] std::optional<Eigen::Vector3d> predicted_target(int64_t stamp_ns,
                                                                Eigen::Vector3d* velocity) const;
  bool measure_flow(const EyeIntrinsics& lk, const EyeIntrinsics& rk, double range_m,
                    GazeStatus* status);
  [[nodiscard]] std::vector<TimedHeadCommand> commands(const StereoFrame& frame, double focal_px,
                                                       const dynamics::LensCommand& lens);
  [[nodiscard]] HeadRates fixation_rates(int64_t stamp_ns, const StereoFrame& frame,
                                         double focal_px) const;

  GazeTrackerSetup setup_;
  GazeStateMachine machine_;
  PursuitController pursuit_;
  CrossChecker cross_checker_;
  ApertureClimber aperture_;
  estimation::AlphaBetaFilter world_track_;
  GazeTrackerCounters counters_;

  std::optional<IntruderCue> cue_;
  uint32_t track_id_ = 0;
  SaccadePlan plan_;
  bool have_plan_ = false;
  cv::Mat template_;                 ///< grey CV_8U; empty: cut at the next fixation frame
  std::vector<EyeFrame> history_;    ///< post-saccade frames, oldest first, at most 3
  Eigen::Vector2d left_error_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d right_error_ = Eigen::Vector2d::Zero();
  bool errors_valid_ = false;
  bool have_disparity_ = false;
  double last_disparity_px_ = 0.0;
  int refused_in_a_row_ = 0;  ///< stereo pairs refused since the last accepted one
  int64_t last_track_stamp_ns_ = 0;
  double target_z_m_ = 0.0;          ///< height of the last triangulated point [m]
  int visual_frames_ = 0;            ///< frames since the last saccade ended
  double aperture_target_ = 0.0;
  double focus_target_ = 0.0;
  double last_range_m_ = 0.0;        ///< cyclopean range of the last 3D point (0: none)
  double previous_aperture_ = 0.0;   ///< the lens aperture of the previous frame
};

}  // namespace argus::gaze
