#pragma once
// Smooth pursuit of seed 001 §2.3.
//
//  1. Head-induced ("background") image motion, eqs. (14)-(18). A static point P seen by a
//     camera of the head moves, relative to that camera, by V = Σ_j −Ω_j ∧ P_j over the
//     joints j that carry the camera, P_j the point relative to a point on joint j's axis
//     (each joint only rotates: V_Trans = 0). Its image moves by eq. (14):
//       v_u = f v_x / z − f v_z x / z²,   v_v = f v_y / z − f v_z y / z².
//     OCR reading: eqs. (15)-(18) print V_j = −^camT_j · (−Ω_j ∧ P_j), a double minus that
//     contradicts the line above them ("V_ref = −Ω ∧ P"); we take V_j = ^camR_j (−Ω_j ∧ P_j),
//     the velocity of a static point seen from a rotating frame, and the tests check it
//     against finite differences of the head kinematics. The seed's MDOF head has a swing
//     joint; the argus head (common/kinematics/pan_tilt_head.hpp) has none: V_swing = 0, and
//     Ω_eye is the vergence rate about the eye's vertical axis.
//
//  2. Target image velocity: the single-motion flow of eqs. (11)-(13) on the difference
//     images of eq. (10), which remove the background motion p (common/vision/single_motion):
//     q is the target's motion on the retina. The seed: "q = p + q' where q' is the real
//     image object motion"; q' = q − p is what the target does on its own, independent of
//     the head's motion, and is what the Kalman filters are given.
//
//  3. Two constant-acceleration Kalman filters (left eye, right eye; one
//     estimation::ConstantAccelerationKalman per image axis, H = [0 1 0]: they measure the
//     velocity), predicted to each command time t_m: X_{m|k} = F(t_m − t_k) X_{k|k}. A
//     command every command_period_ns (seed: "every 10ms").
//
//  4. Neck velocity from the cyclopean eye velocity (the average of both filtered velocities)
//     plus the position term, V_des = V + K_p Δ. The seed converts image to joint velocity
//     implicitly; here the 2x2 Jacobian J (px/s per rad/s of pan and tilt, eqs. (14)-(18)
//     at the fixated point, averaged over both eyes) does it: V solves J V = −q'_c (the head
//     moves so that the target's image stands still), Δ solves J Δ = −e_c (the angles that
//     bring the cyclopean fixation error e_c [px] to the centre), K_p diagonal [1/s].
//
//  5. Vergence from the two filters' horizontal velocity difference, eq. (9)
//     (vergence.hpp), plus the correlation position term.
//
// Units: image velocities [px/s], positions [px] from the principal point (x right, y down),
// joint rates [rad/s], times from the message stamps [ns].

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/estimation/kalman.hpp"
#include "common/kinematics/pan_tilt_head.hpp"
#include "common/vision/single_motion.hpp"
#include "services/binocular_tracker/core/status.hpp"
#include "services/binocular_tracker/core/vergence.hpp"

namespace argus::gaze {

enum class Eye : int { kLeft = 0, kRight = 1 };

struct HeadRates {
  double pan_rad_s = 0.0;
  double tilt_rad_s = 0.0;             ///< positive looks up (as the tilt angle)
  double vergence_left_rad_s = 0.0;    ///< positive converging
  double vergence_right_rad_s = 0.0;   ///< positive converging
};

struct ImageVelocity {
  Status status = Status::kDegenerate;  ///< kOk; kNonFinite; kDegenerate (f <= 0, depth <= 0)
  Eigen::Vector2d px_s = Eigen::Vector2d::Zero();  ///< image velocity [px/s], 0 unless kOk
};

/// Eqs. (14)-(18): image velocity [px/s] in `eye` of a static world point seen at
/// `pixel_px` (offset from the principal point) at depth `depth_m` (camera z), caused by the
/// joint rates of the head at angles q.
[[nodiscard]] ImageVelocity head_induced_image_velocity(const kinematics::PanTiltHeadGeometry& g,
                                                        const kinematics::HeadAngles& q,
                                                        const HeadRates& rates, Eye eye,
                                                        const Eigen::Vector2d& pixel_px,
                                                        double depth_m, double focal_px);

struct TargetMotionParams {
  /// Single-motion flow of eqs. (11)-(13); its window is ignored: the fovea is used.
  vision::SingleMotionParams flow;
  /// Side [px] of the square foveal window, centred on the image centre, where the flow is
  /// computed (seed 001 §2.3: "motion will be computed near the origin of the image
  /// coordinate system"). Chosen: 64 px, the seed's finest level. >= 16.
  int fovea_px = 64;
};

void validate(const TargetMotionParams& p);

struct TargetImageMotion {
  /// kOk; kEmptyInput / kNonFinite / kDegenerate (bad image, see image_check.hpp); kSizeMismatch
  /// (frames of different sizes or smaller than the fovea); kNonFinite / kDegenerate also for a
  /// NaN background velocity or dt <= 0; kDegenerate when the flow has no valid estimate (a flat
  /// fovea or an aperture problem); kOutOfRange when the background motion over one frame is
  /// so large that less of the fovea than the coarsest flow level (16 px) survives its
  /// removal (the head is moving too fast: a saccade).
  Status status = Status::kDegenerate;
  Eigen::Vector2d total_px_s = Eigen::Vector2d::Zero();  ///< q: the target on the retina
  Eigen::Vector2d own_px_s = Eigen::Vector2d::Zero();    ///< q' = q − p
  double conditioning = 0.0;                             ///< of the flow (0..0.25)
};

/// q and q' of one eye from three consecutive frames (t, t+1, t+2) taken dt_s apart and the
/// head-induced image velocity p = background_px_s [px/s] (head_induced_image_velocity).
[[nodiscard]] TargetImageMotion target_image_velocity(const cv::Mat& frame_t,
                                                      const cv::Mat& frame_t1,
                                                      const cv::Mat& frame_t2,
                                                      const Eigen::Vector2d& background_px_s,
                                                      double dt_s,
                                                      const TargetMotionParams& params);

struct PursuitParams {
  /// Each of the four filters (2 eyes x 2 axes), in px: jerk PSD [px²/s⁵] and the velocity
  /// measurement noise [px/s]. The seed gives no V, W; chosen for a walker at 3-8 m in a
  /// 25 Hz, ~800 px focal length image (a few tens of px/s, changing over ~1 s).
  estimation::ConstantAccelerationKalmanParams kalman{
      .jerk_psd = 2.0e4, .velocity_sigma = 5.0, .gate_sigma = 6.0};
  /// Initial standard deviations [px, px/s, px/s²] of the filter state at the first
  /// measurement (position 0, the velocity measured, acceleration 0). > 0.
  double initial_position_sigma_px = 5.0;
  double initial_velocity_sigma_px_s = 20.0;
  double initial_accel_sigma_px_s2 = 50.0;
  /// Command period [ns] (seed 001 §2.3: "every 10ms"). > 0.
  int64_t command_period_ns = 10'000'000;
  /// K_p of V_des = V + K_p Δ, diagonal (pan, tilt) [1/s]. Not in the seed: 3/s removes
  /// a position error in ~0.3 s without overshoot at a 10 ms command period. >= 0.
  double pan_position_gain_per_s = 3.0;
  double tilt_position_gain_per_s = 3.0;
  /// The filters are predicted at most this far past their last measurement [s]: beyond it,
  /// the velocity is held (a constant-acceleration extrapolation over a long occlusion runs
  /// away). Chosen 0.5 s. > 0.
  double max_prediction_s = 0.5;
  /// Depth [m] used for the Jacobian when the vergence does not triangulate (parallel eyes).
  /// > 0. The image motion of a fixated point under pan/tilt barely depends on it.
  double fallback_depth_m = 10.0;
  VergenceParams vergence;
};

void validate(const PursuitParams& p);

/// One eye's measurement on one frame.
struct EyeMeasurement {
  bool velocity_valid = false;  ///< own_velocity_px_s holds q' (target_image_velocity kOk)
  Eigen::Vector2d own_velocity_px_s = Eigen::Vector2d::Zero();  ///< q' [px/s]
  bool position_valid = false;  ///< fixation_error_px holds a correlation/centroid measurement
  Eigen::Vector2d fixation_error_px = Eigen::Vector2d::Zero();  ///< target − centre [px]
};

struct PursuitCommand {
  /// kOk; kEmptyInput (no velocity measured yet in either eye); kNonFinite (NaN angles or
  /// focal length); kDegenerate (focal_px <= 0, or a singular pan/tilt Jacobian, e.g. the
  /// neck looking straight up). rates are 0 unless kOk.
  Status status = Status::kEmptyInput;
  int64_t stamp_ns = 0;
  HeadRates rates;                                          ///< V_des and the vergence rate
  Eigen::Vector2d left_velocity_px_s = Eigen::Vector2d::Zero();   ///< predicted q'_l
  Eigen::Vector2d right_velocity_px_s = Eigen::Vector2d::Zero();  ///< predicted q'_r
  Eigen::Vector2d cyclopean_velocity_px_s = Eigen::Vector2d::Zero();  ///< (q'_l + q'_r) / 2
  double flow_disparity_x_px_s = 0.0;                       ///< Δv_x = q'_l,x − q'_r,x
};

/// The stamps k · period_ns (k integer) in [from_ns, to_ns): the commands due between two
/// frames. Empty for to_ns <= from_ns or period_ns <= 0.
[[nodiscard]] std::vector<int64_t> command_stamps(int64_t from_ns, int64_t to_ns,
                                                  int64_t period_ns);

class PursuitController {
 public:
  /// Throws argus::Error (usage) for invalid params.
  explicit PursuitController(const PursuitParams& params);

  /// Filters one frame's measurements taken at stamp_ns. A stamp not after the eye's last
  /// update is counted (stale_count) and ignored; an invalid velocity leaves that eye's
  /// filters to predict. The latest position errors are kept for the position terms.
  void update(int64_t stamp_ns, const EyeMeasurement& left, const EyeMeasurement& right);

  /// The command at stamp_ns (typically one of command_stamps()): filters predicted to
  /// stamp_ns, neck V_des = V + K_p Δ, vergence rate of eq. (9) + position term.
  /// `angles` are the head's joint angles, focal_px the focal length [px].
  [[nodiscard]] PursuitCommand command(int64_t stamp_ns, const kinematics::PanTiltHeadGeometry& g,
                                       const kinematics::HeadAngles& angles,
                                       double focal_px) const;

  /// Forget everything (after the target was lost).
  void reset();

  [[nodiscard]] bool initialised() const;
  /// Predicted q' of `eye` at stamp_ns; nullopt before its first measurement.
  [[nodiscard]] std::optional<Eigen::Vector2d> predicted_velocity(Eye eye, int64_t stamp_ns) const;
  [[nodiscard]] const estimation::ConstantAccelerationKalman& filter(Eye eye, int axis) const;
  [[nodiscard]] uint64_t stale_count() const { return stale_; }
  [[nodiscard]] const PursuitParams& params() const { return params_; }

 private:
  struct EyeFilters {
    std::array<estimation::ConstantAccelerationKalman, 2> axis;
    bool initialised = false;
    int64_t last_stamp_ns = 0;
    bool has_position = false;
    Eigen::Vector2d fixation_error_px = Eigen::Vector2d::Zero();
  };
  void update_eye(EyeFilters& f, int64_t stamp_ns, const EyeMeasurement& m);

  PursuitParams params_;
  std::array<EyeFilters, 2> eyes_;
  uint64_t stale_ = 0;
};

}  // namespace argus::gaze
