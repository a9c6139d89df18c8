#pragma once
// The gaze controller of seed 001 §2.4 (Fig. 9, "State Transition System"): five states,
// Waiting, Fixation, Pursuit, Vergence and µSaccade, "each one of these states receives
// control commands from the previous state, and triggers the next state in a closed loop".
// Fig. 9 itself is lost in the OCR; the transitions below are read from the text of §2.2-2.4
// and the issue (Waiting → (µ)Saccade → Fixation → Pursuit ⇄ Vergence, Waiting when lost):
//
//   Waiting     → Saccade       the surveillance tracker cues an intruder (§2.1: "if one of
//                               the intruders approaches a critical area the active system
//                               starts its tracking").
//   (µ)Saccade  → Fixation      the head has settled on the saccade target (position control;
//                               "no visual information is processed" during it, §2.4).
//               → Waiting       saccade_timeout_s without settling (the head is blocked).
//   Fixation    → Pursuit       the correlation puts the target within fixation_tolerance_px
//                               of both image centres (§2.2: "perfect fixation of both eyes").
//               → Waiting       fixation_timeout_s without fixating.
//   Pursuit     → Vergence      the target leaves the horopter: |horizontal disparity| or
//                               |flow disparity Δv_x| above its enter threshold (§2.3: "if the
//                               target is moving outside the horopter ... this displacement is
//                               used to control the vergence angles").
//   Vergence    → Pursuit       both below their exit thresholds (hysteresis).
//   Fixation, Pursuit, Vergence → µSaccade   α − α_min > 0 (§2.4; "saccades have higher
//                               priority than pursuit", §2.3).
//   Fixation, Pursuit, Vergence → Waiting    the target is not seen for lost_timeout_s.
//   Fixation, Pursuit, Vergence → Saccade    the cross-check flags a disagreement and
//                               reacquire_on_cross_check is set (issue 9: "by config, makes
//                               the head re-acquire"): a saccade to the surveillance position.
//
// The seed lists one saccade state, µSaccade. We keep two values: kSaccade, planned from the
// surveillance tracker's ground position (the gross saccade of §2.2), and kMicroSaccade,
// planned from the head's own Kalman prediction (§2.4); they behave alike.
//
// α (§2.4): "the view direction difference between head fixation point and the target in
// space"; α_min: the largest such angle at which "foveal image processing can still yield
// reliable results" (the seed calls it the minimum: a µsaccade is needed once α exceeds it).
// view_angle_rad() computes α from 3D points, view_angle_from_image_rad() from the fixation
// errors in the two images.
//
// Priority within a step: cross-check, lost target, µsaccade rule, then the state's own rule.
// At most one transition per step. Time comes from the inputs' stamps only.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "services/binocular_tracker/core/status.hpp"

namespace argus::gaze {

enum class GazeState : int {
  kWaiting = 0,
  kSaccade = 1,       ///< gross saccade to the surveillance position
  kMicroSaccade = 2,  ///< µsaccade of §2.4, from the head's own prediction
  kFixation = 3,
  kPursuit = 4,
  kVergence = 5,
};

enum class TransitionCause : int {
  kTargetCued = 0,        ///< Waiting → Saccade
  kSaccadeComplete,       ///< (µ)Saccade → Fixation
  kSaccadeTimeout,        ///< (µ)Saccade → Waiting
  kFixated,               ///< Fixation → Pursuit
  kFixationTimeout,       ///< Fixation → Waiting
  kLeftHoropter,          ///< Pursuit → Vergence
  kOnHoropter,            ///< Vergence → Pursuit
  kMicroSaccade,          ///< α − α_min > 0 → µSaccade
  kTargetLost,            ///< → Waiting
  kCrossCheckFailed,      ///< → Saccade (re-acquire)
};

[[nodiscard]] std::string_view to_string(GazeState state);
[[nodiscard]] std::string_view to_string(TransitionCause cause);

struct GazeStateParams {
  /// α_min of §2.4 [rad]: a µsaccade when the view angle to the target exceeds it. The seed
  /// gives no value. Chosen: 0.03 rad (1.7°), ~24 px at f = 800 px: inside the 64 px fovea.
  /// > 0.
  double alpha_min_rad = 0.03;
  /// Fixation → Pursuit when both eyes' fixation error norms are <= this [px]. Chosen: 2 px
  /// (the pursuit target is 5 px). > 0.
  double fixation_tolerance_px = 2.0;
  /// Pursuit → Vergence above either enter threshold, Vergence → Pursuit when both are below
  /// the exit thresholds: horizontal position disparity |e_l,x − e_r,x| [px] and flow
  /// disparity |Δv_x| [px/s]. Chosen: 3 px / 1.5 px and 10 px/s / 5 px/s. exit < enter, > 0.
  double vergence_enter_disparity_px = 3.0;
  double vergence_exit_disparity_px = 1.5;
  double vergence_enter_flow_px_s = 10.0;
  double vergence_exit_flow_px_s = 5.0;
  /// The target is lost after this long [s] without being seen (flow or correlation
  /// invalid) in Fixation, Pursuit or Vergence. Chosen: 0.5 s (12 frames at 25 Hz): a pillar
  /// passing in front of a walker must not end the pursuit, and in the closed loop a 0.12 m
  /// pillar 3.7 m from the head hid a walker at 6 m for 0.32 s (0.3 s ended the pursuit,
  /// offline/test/gaze_closed_loop_test.cpp). > 0.
  double lost_timeout_s = 0.5;
  /// A saccade that has not settled after this long [s] is abandoned. Chosen: 2 s (a full
  /// pan at the plant's 180 °/s takes about 1.1 s). > 0.
  double saccade_timeout_s = 2.0;
  /// Fixation that has not converged after this long [s] is abandoned. Chosen: 1 s. > 0.
  double fixation_timeout_s = 1.0;
  /// A cross-check disagreement makes the head re-acquire (issue 9, by config).
  bool reacquire_on_cross_check = true;
};

void validate(const GazeStateParams& p);

/// One step's inputs (one stereo frame).
struct GazeInputs {
  int64_t stamp_ns = 0;
  bool target_cued = false;       ///< the surveillance tracker has an intruder to look at
  bool saccade_complete = false;  ///< saccade_complete() of saccade.hpp
  bool target_visible = false;    ///< the fovea processing found the target in both eyes
  double alpha_rad = 0.0;         ///< view angle to the target (NaN: not visible)
  Eigen::Vector2d left_error_px = Eigen::Vector2d::Zero();   ///< fixation errors, if visible
  Eigen::Vector2d right_error_px = Eigen::Vector2d::Zero();
  double flow_disparity_x_px_s = 0.0;  ///< Δv_x (PursuitCommand), 0 if unknown
  bool cross_check_failed = false;     ///< CrossChecker::flagged()
};

struct GazeTransition {
  GazeState from = GazeState::kWaiting;
  GazeState to = GazeState::kWaiting;
  TransitionCause cause = TransitionCause::kTargetCued;
  int64_t stamp_ns = 0;
  std::string detail;  ///< the numbers behind the cause, e.g. "alpha 0.052 rad > 0.030 rad"
};

struct GazeStep {
  GazeState state = GazeState::kWaiting;       ///< after this step
  std::optional<GazeTransition> transition;    ///< the transition this step made, if any
};

/// α from 3D points [m]: the angle at the cyclopean eye between the head's fixation point
/// and the target. kNonFinite; kDegenerate when either point is at the cyclopean eye.
[[nodiscard]] Scalar view_angle_rad(const Eigen::Vector3d& cyclopean_world,
                                    const Eigen::Vector3d& fixation_world,
                                    const Eigen::Vector3d& target_world);

/// α from the fixation errors [px]: the larger of the two eyes' angles atan(‖e‖ / f) (the
/// foveal processing must work in both). kNonFinite; kDegenerate for focal_px <= 0.
[[nodiscard]] Scalar view_angle_from_image_rad(const Eigen::Vector2d& left_error_px,
                                               const Eigen::Vector2d& right_error_px,
                                               double focal_px);

class GazeStateMachine {
 public:
  /// Starts in Waiting. Throws argus::Error (usage) for invalid params.
  explicit GazeStateMachine(const GazeStateParams& params);

  GazeStep step(const GazeInputs& in);

  [[nodiscard]] GazeState state() const { return state_; }
  /// Time [s] spent in the current state, from the stamps.
  [[nodiscard]] double time_in_state_s() const;
  [[nodiscard]] uint64_t transition_count() const { return transitions_; }
  /// Steps whose stamp was not after the previous one: taken as no time passing.
  [[nodiscard]] uint64_t non_increasing_stamps() const { return non_increasing_; }

 private:
  GazeStep go(GazeState to, TransitionCause cause, int64_t stamp_ns, std::string detail);
  [[nodiscard]] bool visual_state() const;

  GazeStateParams params_;
  GazeState state_ = GazeState::kWaiting;
  bool started_ = false;
  int64_t now_ns_ = 0;
  int64_t entered_ns_ = 0;
  int64_t last_seen_ns_ = 0;
  uint64_t transitions_ = 0;
  uint64_t non_increasing_ = 0;
};

}  // namespace argus::gaze
