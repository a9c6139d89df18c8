#pragma once
// Strategy `flow_junction` of argus-nav: seed 002 §3.2-3.3 and §4.
//
//   1. The grey frame is resized to a quarter of its width and height (§3.2: "after resizing
//      the grayscale image to the quarter of the original frame") and Horn-Schunck flow is
//      computed between consecutive frames (§3.1, common/vision/horn_schunck.hpp).
//   2. Straight flight (§3.2, Table 2): a template slides along a horizontal strip of the
//      flow magnitude; the centre C_c of the minimum-sum template gives ψ_p1; ψ_r = ψ + ψ_p1.
//   3. After a turn (Table 3): the expected template position C_e of the sums gives ψ_p2;
//      ψ_r = ψ + ψ_p1 + ψ_p2.
//   4. Junctions (§3.3, Table 4, eqs. (24)-(26)): the variances v_mL, v_mR of the gradient of
//      the temporal flow difference on the image halves both below T_L, with the ratio of
//      the larger to the smaller below 1.5, mean a junction. Then the action (left, right,
//      straight) whose predicted position is nearest (Euclidean) to the goal is taken.
//   5. §4: 1 m/s straight flight; turns on the spot with zero forward speed and the flow
//      computation stopped ("the turning maneuvers bring highly difficult scenes").
//
// Sign convention. The seed's Tables 2 and 3 give ψ_p1 = −7° for a free area on the LEFT
// (C_c small) and ψ_p2 = +7° for obstacles on the left (C_e small): the seed's yaw is
// positive to the right (aeronautic z down). argus yaw is positive counter-clockwise (to the
// left, types.hpp), so every table value is used with the opposite sign: both tables still
// steer towards the free area and away from the obstacles.
//
// Per-frame, pure: no clock (the view's stamp), no I/O, no threads; buffers are reused from
// frame to frame. Only the goal and the vehicle's own position/yaw (GPS-like, as in the
// seed) are used for the decisions: never a map.

#include <array>
#include <string_view>

#include <opencv2/core.hpp>

#include "common/vision/flow_stats.hpp"
#include "common/vision/horn_schunck.hpp"
#include "services/uav_navigator/core/types.hpp"

namespace argus::nav {

// ---- Tables 2 and 3 -------------------------------------------------------------------------

/// The pixel thresholds of Tables 2 and 3 and the corrections they prescribe.
///
/// The seed gives the thresholds in pixels of the quarter-size flow image: 55, 65, 75, 85, 95,
/// 105, symmetric about 80 (the 0° band is 75..85). 80 must be the centre of the image: the
/// flow image was 160 px wide, i.e. a 640 px original frame resized to a quarter (the rows
/// 187..374 of the strip then are rows of the 480 px original, 0.39..0.78 of the height).
/// We keep the thresholds as fractions of the flow image width (x/160) so that any camera
/// resolution gets the seed's angles of view.
struct YawTable {
  /// Band edges as fractions of the flow image width: seed 002 Table 2 (55..105 of 160 px).
  std::array<double, 6> edges_frac = {55.0 / 160, 65.0 / 160, 75.0 / 160,
                                      85.0 / 160, 95.0 / 160, 105.0 / 160};
  /// |ψ| of the outer, second, third band [rad]: seed 002 Table 2: 7°, 3°, 1.5° (centre 0°).
  std::array<double, 3> corrections_rad = {0.12217304763960307, 0.05235987755982989,
                                           0.02617993877991494};
};

/// Seed 002 Table 2: ψ_p1 from the centre C_c [px] of the minimum-sum template in an image of
/// `width_px` (argus sign: positive = turn left, towards a free area on the left).
///   C_c < 55: 7° | 55 ≤ C_c < 65: 3° | 65 ≤ C_c < 75: 1.5° | 75 ≤ C_c ≤ 85: 0 |
///   85 < C_c ≤ 95: −1.5° | 95 < C_c ≤ 105: −3° | C_c > 105: −7°   (thresholds × width/160)
[[nodiscard]] double psi_p1_rad(double centre_px, int width_px, const YawTable& table = {});

/// Seed 002 Table 3: ψ_p2 from the expected template centre C_e [px]: the same bands with
/// the opposite sign (the expected value lies towards the obstacles: turn away from it).
[[nodiscard]] double psi_p2_rad(double expected_centre_px, int width_px, const YawTable& table = {});

/// Seed 002 Table 3: T_e = Σ i·T_s(i) / Σ T_s(i), the expected start column of the template
/// with the sums as weights (start of template i is i·step_px); C_e = T_e + (T_ℓ − 1)/2 [px].
/// With all sums zero (no flow) the middle start position is returned.
[[nodiscard]] double expected_centre_px(const vision::TemplateScan& scan, int template_width_px, int step_px);

// ---- Table 4 ----------------------------------------------------------------------------------

struct JunctionTest {
  double ratio = 1.0;  ///< max(v_mL, v_mR) / min(v_mL, v_mR); +inf if one side is 0 alone
  bool below_threshold = false;  ///< v_mL < T_L and v_mR < T_L
  bool junction = false;         ///< below_threshold and ratio < ratio_limit
};

/// Seed 002 Table 4: ratio = v_mR/v_mL if ≥ 1 else v_mL/v_mR; junction when v_mL < T_L and
/// v_mR < T_L and ratio < ratio_limit (1.5 in the seed). Both zero: ratio 1.
[[nodiscard]] JunctionTest junction_test(double v_ml, double v_mr, double threshold_tl, double ratio_limit = 1.5);

enum class JunctionAction { kStraight = 0, kLeft = 1, kRight = 2 };
[[nodiscard]] std::string_view to_string(JunctionAction a);

struct ActionChoice {
  JunctionAction action = JunctionAction::kStraight;
  /// Distance to the goal from the position predicted for each action, indexed by
  /// JunctionAction (straight, left, right) [m].
  std::array<double, 3> distance_m{};
};

/// Seed 002 §3.3: "the Euclidean distance between the vehicle and the destination point is
/// evaluated" for the three actions: the position predicted after flying `lookahead_m` along
/// the heading (straight) or along the heading turned by ±`turn_angle_rad` (left +, right −).
/// The smallest wins; ties prefer straight, then left.
[[nodiscard]] ActionChoice choose_action(const Eigen::Vector2d& position_m, double yaw_rad, const Goal& goal,
                                         double lookahead_m, double turn_angle_rad);

// ---- the strategy -------------------------------------------------------------------------------

struct FlowJunctionParams {
  /// Flow image = frame / downscale per side (seed 002 §3.2: quarter of the original frame).
  int downscale = 4;
  /// The flow is computed on every `flow_frame_gap`-th frame, between it and the frame that
  /// many frames before (the command is held in between). At 25 Hz and 1 m/s consecutive
  /// frames move the camera 4 cm: on the 160 px image the flow is then a few hundredths of a
  /// pixel, below the Horn-Schunck noise (measured: mean |flow| 0.05-0.1 px). 5 frames
  /// (0.2 s, 5 Hz decisions, about the rate of the seed's Simulink/Google Earth loop) give
  /// five times the signal. Not in the seed.
  int flow_frame_gap = 5;
  /// true: ψ_r = ψ + ψ_p1 + ψ_p2 with ψ the measured yaw (seed 002 Tables 2-3 literally: the
  /// corrections accumulate into a yaw rate). false: ψ is the heading of the current leg (the
  /// start heading, then the heading each turn ended on), so the corrections offset the
  /// heading by at most 7° (+7°) instead of integrating. The literal reading turns the vehicle
  /// away from the only row of buildings of a street at the edge of the city until it faces
  /// the open field (measured); see the .cpp. Not in the seed.
  bool accumulate_yaw = false;
  /// Focal length of the full-size frame [px]; > 0: the rotational flow of the vehicle's own
  /// yaw and pitch change between the two frames (from its state: Δψ, Δθ) is removed before
  /// the statistics, to first order (u -= f·Δψ, v += f·Δθ on the flow image). The seed does
  /// not derotate; at 25 Hz every ψ_p1 step makes a yaw motion whose flow (f·Δψ, about 1 px
  /// for 0.5°) swamps the translational flow of 1 m/s (measured). 0: off (the seed).
  double derotate_fx_px = 0.0;
  /// Horn-Schunck (seed 002 §3.1). α in grey levels; the seed gives no value. Single level:
  /// at 1 m/s and 25 Hz the flow on the quarter image stays well below a pixel per frame.
  vision::HornSchunckParams hs{.alpha = 10.0F, .iterations = 60, .tolerance = 0.0F, .check_every = 10,
                               .average = vision::LaplacianAverage::kHornSchunck, .presmooth_sigma = 1.0F};
  /// The strip of Fig. 4 as fractions of the image height: rows 187..374 of the 480 px
  /// original (seed 002 §3.2, "determined experimentally").
  double strip_top_frac = 187.0 / 480.0;
  double strip_bottom_frac = 374.0 / 480.0;
  /// Template width T_ℓ as a fraction of the flow image width (the seed gives no value;
  /// Fig. 4 shows a template of about a quarter of the window).
  double template_width_frac = 0.25;
  int template_step_px = 1;
  YawTable table{};

  /// T_L of Table 4, in the units of our flow (px/frame on the quarter image, variances of
  /// the gradient of the frame-to-frame flow difference). See the .cpp for the measurement.
  ///
  /// Measured in the default city (1 m/s, 10 m, flow_frame_gap 5, derotated, medians of 5):
  /// with buildings on both sides v_mL, v_mR are about 0.1-0.6; when both halves look into
  /// the openings of a crossing street they fall to 0.01-0.05. The seed's 1.5 is in the
  /// units of its own flow (Matlab, Google Earth frames) and is above everything we measure;
  /// 0.06 lies between the two populations.
  double junction_threshold = 0.06;
  /// v_mL, v_mR enter Table 4 as the median of the last this many flow computations (the
  /// single values have spikes of 10x from attitude motion; not in the seed). 1: raw.
  int statistics_median = 5;
  double junction_ratio_limit = 1.5;  ///< seed 002 Table 4
  vision::GradientComponents gradient = vision::GradientComponents::kBoth;
  /// A junction is declared after this many consecutive frames pass Table 4 (debounce;
  /// the seed's Fig. 9 shows it over two frames, n+11 and n+12).
  int junction_confirm_frames = 2;
  /// Flow computations after a start/turn before Table 4 is evaluated (the flow needs a few
  /// frames to settle after the speed-up; not in the seed).
  int warmup_frames = 10;

  double cruise_speed_mps = 1.0;      ///< seed 002 §4: 1 m/s straight flight
  double cruise_altitude_m = 10.0;    ///< seed 002 §4: ten metres
  double turn_angle_rad = 1.5707963267948966;  ///< a turn at a junction: 90°
  /// Prediction distance of choose_action() [m] (the seed does not say; a street segment).
  double decision_lookahead_m = 20.0;
  /// After a turn decision, fly on this far before turning [m]: the openings are seen at the
  /// image edges (±30°), i.e. some metres before the crossing street is abeam. Not in the seed.
  double turn_advance_m = 21.0;
  /// After any decision Table 4 is disarmed for this distance [m] so that the same junction
  /// is not taken twice (not in the seed).
  double rearm_distance_m = 20.0;
  /// A turn is over when |ψ_ref − ψ| < this [rad] and |yaw rate| is small.
  double turn_done_tolerance_rad = 0.035;
  /// Table 3 (ψ_p2) is applied for this distance after a turn [m].
  double post_turn_distance_m = 15.0;
};

/// Throws argus::Error (usage) naming the field for a bad value.
void validate(const FlowJunctionParams& p);

enum class FlowJunctionState {
  kCruise,   ///< straight flight, Tables 2 (and 3 after a turn) and 4 active
  kAdvance,  ///< a turn was decided: fly on turn_advance_m, flow running, Table 4 disarmed
  kTurn,     ///< turning on the spot, flow paused
};
[[nodiscard]] std::string_view to_string(FlowJunctionState s);

/// Everything behind one frame's decision.
struct FlowJunctionDiagnostics {
  int64_t stamp_ns = 0;
  FlowJunctionState state = FlowJunctionState::kCruise;
  bool flow_computed = false;   ///< false: first frame after a pause, or paused
  bool flow_paused = false;     ///< turning (seed 002 §4)
  int flow_width_px = 0, flow_height_px = 0;
  int hs_iterations = 0;
  double mean_flow_px = 0.0;    ///< mean |flow| over the image [px/frame]
  // Table 2
  double template_centre_px = -1;  ///< C_c
  double min_template_sum = 0;     ///< T_c
  double psi_p1_rad = 0;
  // Table 3
  bool post_turn = false;          ///< ψ_p2 applied
  double expected_centre_px = -1;  ///< C_e
  double psi_p2_rad = 0;
  // Table 4
  bool statistics_valid = false;   ///< two flows in a row were available
  vision::JunctionStatistics statistics{};  ///< v_xL, v_xR, v_yL, v_yR, v_mL, v_mR
  double ratio = 1.0;
  bool below_threshold = false;
  double v_ml_median = 0, v_mr_median = 0;  ///< what Table 4 was given (statistics_median)
  bool junction_frame = false;     ///< this frame passes Table 4
  bool junction_armed = false;     ///< Table 4 may declare a junction now
  bool junction = false;           ///< a junction was declared on this frame
  /// Valid when `junction`: the action taken and the three distances that chose it.
  ActionChoice decision{};
  double yaw_rad = 0, yaw_ref_rad = 0;
};

/// One decision at a junction, for the record.
struct JunctionDecision {
  int64_t stamp_ns = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0;
  double v_ml = 0, v_mr = 0, ratio = 0;  ///< what Table 4 was given (medians)
  ActionChoice choice{};
};

class FlowJunction {
 public:
  /// Throws argus::Error (usage) for bad params.
  explicit FlowJunction(const FlowJunctionParams& params);

  struct Output {
    Command command;
    const FlowJunctionDiagnostics& diagnostics;
  };

  /// One frame: `frame` is the full-size image (CV_8UC1 grey or CV_8UC3 BGR), `view` the
  /// vehicle state of the same stamp, `goal` the destination. Call it for every frame of
  /// the navigate phase, in order.
  /// @throws argus::Error (kUsage) for an empty frame or one whose size changes.
  Output step(const cv::Mat& frame, const VehicleView& view, const Goal& goal);

  /// Forget the previous frames (e.g. after the navigate phase was left and entered again).
  void reset();

  [[nodiscard]] const FlowJunctionParams& params() const { return params_; }
  [[nodiscard]] const FlowJunctionDiagnostics& diagnostics() const { return diag_; }
  [[nodiscard]] FlowJunctionState state() const { return state_; }

 private:
  void check_frame(const cv::Mat& frame);
  void prepare(const cv::Mat& frame);
  void compute_flow(FlowJunctionDiagnostics& d);
  void pause_flow();
  Command cruise_command(const VehicleView& view) const;

  FlowJunctionParams params_;
  FlowJunctionDiagnostics diag_;
  FlowJunctionState state_ = FlowJunctionState::kCruise;
  cv::Size frame_size_{0, 0};
  cv::Mat grey_, small_, prev_small_;
  int frames_since_flow_ = 0;
  std::array<double, 32> hist_l_{}, hist_r_{};
  int hist_n_ = 0, hist_next_ = 0;
  double prev_frame_yaw_rad_ = 0, prev_frame_pitch_rad_ = 0, frame_yaw_rad_ = 0, frame_pitch_rad_ = 0;
  double leg_yaw_rad_ = 0;
  bool have_leg_ = false;
  Command held_{};
  FlowJunctionDiagnostics held_diag_{};
  cv::Mat flow_, prev_flow_, magnitude_;
  vision::HsWorkspace workspace_;
  bool have_prev_small_ = false, have_prev_flow_ = false;
  int cruise_frames_ = 0;         ///< flow frames since the last start/turn
  int junction_streak_ = 0;
  Eigen::Vector2d disarm_from_m_ = Eigen::Vector2d::Zero();
  bool disarmed_ = false;
  Eigen::Vector2d advance_from_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d turn_end_m_ = Eigen::Vector2d::Zero();
  bool post_turn_ = false;
  JunctionAction pending_ = JunctionAction::kStraight;
  double turn_yaw_ref_rad_ = 0;
  double last_yaw_rad_ = 0;
  bool have_last_yaw_ = false;
};

}  // namespace argus::nav
