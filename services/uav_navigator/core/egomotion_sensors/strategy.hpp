#pragma once
// The egomotion_sensors navigation strategy of seed 000 (Yuan & Mallot) §3-6, one step per
// forward-camera frame:
//   §3  LK points of the previous frame tracked into this one (common/vision/lucas_kanade)
//   §4  static / dynamic / outlier split (common/estimation/motion_separation)
//   §5  egomotion (ω, t) and the range of every static point (common/estimation/egomotion)
//   §6  five directional distance sensors plus one looking down (sensors.hpp), depth
//       clusters (clusters.hpp), fuzzy near/medium/far (fuzzy.hpp), the FA/AC/NA vote
//       (vote.hpp), view control (view_control.hpp), height control (height_control.hpp).
//
// Scale. Eq. (20) gives the range only up to the translation scale (range / speed, i.e. a
// time to contact). The vehicle state matched to the frame gives the speed, so ranges are
// in metres: range_m = range_over_speed_s · |velocity|. Below min_speed_for_depth_mps the
// translation is not observable (and the camera barely moves): the strategy then "probes",
// flying slowly straight on so that depth becomes observable, unless its last decision
// saw the front near (then it holds).
//
// Departures from the seed forced by closed-loop measurements (details at the params):
//   motion_from_vehicle_state  ω, t of eq. (20) and the level frame from the vehicle state
//                              (vehicle_motion.hpp); the seed's own estimate is reported.
//   epipolar_separation        §4's thresholds on the epipolar residuals of that motion
//                              instead of the similarity's (a crossing object looked static).
//   baseline_frames = 3        track over 12 cm instead of 4 cm at 1 m/s.
//   SensorGeometry::down       ±10° instead of ±30° (a nearby wall fooled Table 4).
//
// Pure: no clock, no I/O, no threads; time comes from VehicleView::stamp_ns. Same inputs in
// the same order give identical outputs. Bad input (empty or wrong-type frame, NaN state,
// bad intrinsics, non-increasing stamps, too few points, failed estimates) gives a safe
// command (hover in place) and a reason, never an exception.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <cstddef>
#include <deque>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/estimation/egomotion.hpp"
#include "common/estimation/motion_separation.hpp"
#include "common/vision/lucas_kanade.hpp"
#include "services/uav_navigator/core/egomotion_sensors/clusters.hpp"
#include "services/uav_navigator/core/egomotion_sensors/fuzzy.hpp"
#include "services/uav_navigator/core/egomotion_sensors/height_control.hpp"
#include "services/uav_navigator/core/egomotion_sensors/sensors.hpp"
#include "services/uav_navigator/core/egomotion_sensors/vehicle_motion.hpp"
#include "services/uav_navigator/core/egomotion_sensors/view_control.hpp"
#include "services/uav_navigator/core/egomotion_sensors/vote.hpp"
#include "services/uav_navigator/core/types.hpp"

namespace argus::nav::ego {

struct EgomotionSensorsParams {
  vision::PointSelectionParams selection;      ///< seed 000 §3 point selection
  vision::LucasKanadeParams tracking;          ///< seed 000 §3 LK, e_i < 0.1 px
  estimation::MotionSeparationParams separation;  ///< seed 000 §4
  /// seed 000 §5. min_eigen_ratio lowered from the library's 20 to 5: here the vehicle state
  /// already says whether the camera moves (min_speed_for_depth_mps), and with a 60° field of
  /// view and 4 cm per frame a forward translation gives ratios of about 10 (the tests).
  estimation::EgomotionParams egomotion = {5.0};
  /// Fewer tracked points than this: no decision (hold). >= 2.
  std::size_t min_tracked_points = 20;
  /// Fewer static points than this: no decision (hold). >= 8 (egomotion needs 8).
  std::size_t min_static_points = 12;
  /// Vehicle speed [m/s] below which depth is not observable (see file comment). > 0.
  double min_speed_for_depth_mps = 0.2;
  SensorGeometry geometry;
  ClusterParams clusters;       ///< horizontal sensors
  ClusterParams down_clusters = {3, 0.3, 0.1};  ///< downward sensor (heights of ground points)
  EncodingParams encoding;      ///< fuzzy classes of the horizontal sensors
  VoteParams vote;
  HeightParams height;
  /// Forward speed per flight direction L, FL, F, FR, R [m/s] (seed 002 cruises at 1 m/s;
  /// the sideways behaviours mostly turn). >= 0.
  std::array<double, kDirectionCount> direction_speed_mps = {0.3, 0.8, 1.0, 0.8, 0.3};
  /// Yaw reference offset limit per decision [rad], > 0.
  double max_yaw_offset_rad = 0.5235987755982988;  // 30°
  /// Forward speed while probing for depth [m/s], >= 0 (0: hold instead).
  double probe_speed_mps = 0.5;
  /// Every direction vetoed: turn on the spot by this much towards the goal side [rad].
  double search_yaw_offset_rad = 0.5235987755982988;
  /// Departure from seed 000 §5 (vehicle_motion.hpp, with the measurement that forced it):
  /// take ω and t of eq. (20) from the vehicle state when step() has it. The seed's own
  /// estimate is still computed and reported. false: the seed's (ω, t) as before.
  bool motion_from_vehicle_state = true;
  /// With the motion from the vehicle state: split static, dynamic and outlier points (§4) on
  /// the epipolar residuals of that motion instead of the similarity's eq. (8) (departure,
  /// vehicle_motion.hpp epipolar_residuals_rad_s). false: the seed's similarity always.
  bool epipolar_separation = true;
  /// With the motion from the vehicle state: rays nearer the focus of expansion than this get
  /// no range (no parallax there) [rad], in [0, π/2).
  double min_angle_to_foe_rad = 0.03490658503988659;  // 2°
  /// Track from the frame this many frames back (1 = consecutive frames, the seed), in [1, 8].
  /// Departure: at 1 m/s and 25 Hz one frame is 4 cm and the LK noise swamps the parallax of
  /// eq. (20): median range error 39 % over 1 frame, 9 % over 3 (12 cm), measured on the
  /// rendered course (strategy_test.cpp RangesFromVehicleMotion).
  int baseline_frames = 3;
};

/// Throws argus::Error (usage) naming the first field out of range.
void validate(const EgomotionSensorsParams& params);

enum class Reason : uint8_t {
  kDecided = 0,          ///< the vote chose a direction
  kFirstFrame,           ///< no previous frame yet
  kBadFrame,             ///< empty, not CV_8UC1, or not the camera's size
  kBadState,             ///< NaN/inf in the vehicle view
  kBadCamera,            ///< intrinsics not finite or focal length <= 0
  kBadStamp,             ///< stamp not after the previous frame's
  kTooFewPoints,         ///< fewer than min_tracked_points tracked
  kSeparationFailed,     ///< motion separation returned an error status
  kTooFewStatic,         ///< fewer than min_static_points static points
  kEgomotionFailed,      ///< egomotion returned an error status
  kProbing,              ///< translation not observable (slow): fly slowly on
  kTranslationUnobservable,  ///< not observable although moving, or probing not allowed
  kNoDepth,              ///< no static point has a valid depth
  kAllVetoed,            ///< every direction not acceptable: turn on the spot
};
inline constexpr int kReasonCount = 14;
[[nodiscard]] std::string_view to_string(Reason r);

/// Everything a person needs to follow the decision of one frame.
struct Diagnostics {
  int64_t stamp_ns = 0;
  Reason reason = Reason::kFirstFrame;
  std::string why;  ///< one line: the decision and its cause
  double dt_s = 0.0;
  // seed 000 §3-4
  std::size_t selected_points = 0;  ///< selected in the previous frame
  std::size_t tracked_points = 0;   ///< passed the forward-backward check
  std::size_t static_points = 0;
  std::size_t dynamic_points = 0;
  std::size_t outlier_points = 0;
  bool k1_found = false, k2_found = false;
  double k1_px2 = 0.0, k2_px2 = 0.0;
  /// Every tracked point where it is in THIS frame (q_i = p_i + v_i) [px] and its §4 label,
  /// for pictures and for tests against the world's ground truth. Empty before §4 ran.
  std::vector<Eigen::Vector2d> points_px;
  std::vector<estimation::PointClass> point_labels;
  // seed 000 §5 (camera frame: x right, y down, z forward)
  bool egomotion_valid = false;
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d t_direction = Eigen::Vector3d::Zero();  ///< unit, camera frame
  bool translation_observable = false;
  Eigen::Vector3d egomotion_eigenvalues = Eigen::Vector3d::Zero();  ///< of A (egomotion.hpp)
  /// true: omega_rad_s, t_direction and the depths come from the vehicle state; the seed's
  /// own estimate is in seed_omega_rad_s / seed_t_direction.
  bool motion_from_state = false;
  Eigen::Vector3d seed_omega_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d seed_t_direction = Eigen::Vector3d::Zero();
  double speed_mps = 0.0;          ///< |velocity| from the vehicle view (depth scale)
  std::size_t depth_points = 0;    ///< static points with a valid range
  double heading_azimuth_rad = 0.0;  ///< sensor centre offset (positive right)
  // seed 000 §6
  bool sensors_valid = false;
  std::array<SensorReading, kSensorCount> sensors{};  ///< far left .. far right
  SensorReading down;                                 ///< distance_m = height above ground
  VoteTable vote;
  Direction goal_direction = Direction::kForward;
  bool direction_chosen = false;
  Direction direction = Direction::kForward;
  std::string vote_why;
  VerticalMotion vertical_motion = VerticalMotion::kZero;
  HeightAction height_action = HeightAction::kNoChange;
  double vertical_speed_mps = 0.0;
};

struct StepResult {
  Command command;
  Diagnostics diagnostics;
};

/// Matched image points of two frames and the time between them (seed 000 §3 output).
struct FlowObservation {
  std::span<const Eigen::Vector2d> points_px;  ///< p_i in the previous frame
  std::span<const Eigen::Vector2d> flow_px;    ///< v_i = q_i − p_i [px per frame]
  double dt_s = 0.0;                           ///< > 0
  /// The camera motion over dt_s from the vehicle state, if known (vehicle_motion.hpp).
  const CameraMotion* vehicle_motion = nullptr;
};

/// State the decision carries from frame to frame.
struct DecisionMemory {
  double vertical_speed_mps = 0.0;  ///< last commanded v_z (Table 4 changes it)
  bool front_was_near = false;      ///< last decided front class was near
};

/// seed 000 §4-6 from tracked points to a command (everything after LK). Pure.
/// `diag` must have stamp_ns, dt_s and the §3 counts filled by the caller; the rest is set.
[[nodiscard]] Command decide(const FlowObservation& flow, const VehicleView& view,
                             const ForwardCamera& camera, const Goal& goal,
                             const EgomotionSensorsParams& params, DecisionMemory& memory,
                             Diagnostics& diag);

/// The safe command: hover where the vehicle is, keep its heading.
[[nodiscard]] Command hover_command(const VehicleView& view);

class EgomotionSensors {
 public:
  /// Validates `params` (throws argus::Error (usage)).
  explicit EgomotionSensors(const EgomotionSensorsParams& params = {});

  /// One frame: `grey` CV_8UC1 of camera.width_px x camera.height_px, the vehicle view of the
  /// same stamp, the camera, the goal. Never throws on bad input.
  [[nodiscard]] StepResult step(const cv::Mat& grey, const VehicleView& view,
                                const ForwardCamera& camera, const Goal& goal);

  /// Forgets the previous frame and the height-control state.
  void reset();

  [[nodiscard]] const EgomotionSensorsParams& params() const { return params_; }

 private:
  /// A past frame to track from.
  struct Kept {
    cv::Mat grey;
    std::vector<cv::Point2f> points;
    VehicleView view;
  };
  void keep_frame(const cv::Mat& grey, const VehicleView& view);

  EgomotionSensorsParams params_;
  std::deque<Kept> history_;  ///< oldest first, at most baseline_frames
  DecisionMemory memory_;
};

}  // namespace argus::nav::ego
