#include "services/binocular_tracker/core/pursuit.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/core/error.hpp"
#include "common/core/time.hpp"
#include "services/binocular_tracker/core/image_check.hpp"

namespace argus::gaze {

namespace {

void require(bool ok, const std::string& field, const char* rule) {
  if (!ok) throw usage_error(field + ": " + rule);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

struct JointTwist {
  Eigen::Vector3d omega_world;   ///< angular velocity of the joint [rad/s]
  Eigen::Vector3d origin_world;  ///< a point on its axis [m]
};

std::size_t eye_index(Eye eye) { return static_cast<std::size_t>(eye); }

}  // namespace

ImageVelocity head_induced_image_velocity(const kinematics::PanTiltHeadGeometry& g,
                                          const kinematics::HeadAngles& q, const HeadRates& rates,
                                          Eye eye, const Eigen::Vector2d& pixel_px, double depth_m,
                                          double focal_px) {
  ImageVelocity out;
  const bool finite = std::isfinite(q.pan_rad) && std::isfinite(q.tilt_rad) &&
                      std::isfinite(q.vergence_left_rad) && std::isfinite(q.vergence_right_rad) &&
                      std::isfinite(rates.pan_rad_s) && std::isfinite(rates.tilt_rad_s) &&
                      std::isfinite(rates.vergence_left_rad_s) &&
                      std::isfinite(rates.vergence_right_rad_s) && pixel_px.allFinite() &&
                      std::isfinite(depth_m) && std::isfinite(focal_px);
  if (!finite) {
    out.status = Status::kNonFinite;
    return out;
  }
  if (!(focal_px > 0.0) || !(depth_m > 0.0)) {
    out.status = Status::kDegenerate;
    return out;
  }
  const kinematics::EyePoses poses = kinematics::eye_poses(g, q);
  const Eigen::Isometry3d& T_world_cam =
      eye == Eye::kLeft ? poses.T_world_left_camera : poses.T_world_right_camera;
  // The point, camera frame (pinhole: x = u z / f) and world frame.
  const Eigen::Vector3d p_cam(pixel_px.x() * depth_m / focal_px, pixel_px.y() * depth_m / focal_px,
                              depth_m);
  const Eigen::Vector3d p_world = T_world_cam * p_cam;
  // The joints that carry this camera (pan_tilt_head.hpp frames): pan about the base z axis,
  // tilt about the neck y axis (Rot_y(−tilt): ω = −tilt_rate·y), the eye's vergence about the
  // neck z axis through the eye (left Rot_z(−v_l), right Rot_z(+v_r)).
  const Eigen::Matrix3d R_neck = poses.T_world_neck.linear();
  const double verge_rate =
      eye == Eye::kLeft ? -rates.vergence_left_rad_s : rates.vergence_right_rad_s;
  const std::array<JointTwist, 3> joints{{
      {rates.pan_rad_s * g.T_world_base.linear().col(2), g.T_world_base.translation()},   // (18)
      {-rates.tilt_rad_s * R_neck.col(1), poses.T_world_neck.translation()},              // (16)
      {verge_rate * R_neck.col(2), T_world_cam.translation()},                            // (15)
  }};  // swing (17): the argus head has no swing joint
  // V = Σ −Ω_j ∧ P_j: a static point seen from the rotating camera.
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  for (const JointTwist& j : joints) v_world -= j.omega_world.cross(p_world - j.origin_world);
  const Eigen::Vector3d v = T_world_cam.linear().transpose() * v_world;
  // seed 001 eq. (14).
  const double z = p_cam.z();
  out.px_s = {focal_px * v.x() / z - focal_px * v.z() * p_cam.x() / (z * z),
              focal_px * v.y() / z - focal_px * v.z() * p_cam.y() / (z * z)};
  out.status = Status::kOk;
  return out;
}

void validate(const TargetMotionParams& p) {
  require(p.fovea_px >= 16, "TargetMotionParams.fovea_px", "must be >= 16");
  require(!p.flow.level_sizes_px.empty(), "TargetMotionParams.flow.level_sizes_px",
          "must not be empty");
  int last = 0;
  for (int s : p.flow.level_sizes_px) {
    require(s >= 4 && s > last, "TargetMotionParams.flow.level_sizes_px",
            "must grow and each be >= 4");
    last = s;
  }
  require(p.flow.iterations_per_level >= 1, "TargetMotionParams.flow.iterations_per_level",
          "must be >= 1");
  require(p.flow.min_conditioning > 0.0 && p.flow.min_conditioning < 0.25,
          "TargetMotionParams.flow.min_conditioning", "must be in (0, 0.25)");
}

TargetImageMotion target_image_velocity(const cv::Mat& frame_t, const cv::Mat& frame_t1,
                                        const cv::Mat& frame_t2,
                                        const Eigen::Vector2d& background_px_s, double dt_s,
                                        const TargetMotionParams& params) {
  TargetImageMotion out;
  for (const cv::Mat* f : {&frame_t, &frame_t1, &frame_t2}) {
    const Status s = check_image(*f);
    if (s != Status::kOk) {
      out.status = s;
      return out;
    }
  }
  if (frame_t.size() != frame_t1.size() || frame_t.size() != frame_t2.size() ||
      frame_t.cols < params.fovea_px || frame_t.rows < params.fovea_px) {
    out.status = Status::kSizeMismatch;
    return out;
  }
  if (!background_px_s.allFinite() || !std::isfinite(dt_s)) {
    out.status = Status::kNonFinite;
    return out;
  }
  if (!(dt_s > 0.0)) {
    out.status = Status::kDegenerate;
    return out;
  }
  vision::SingleMotionParams flow = params.flow;
  flow.window = cv::Rect((frame_t.cols - params.fovea_px) / 2, (frame_t.rows - params.fovea_px) / 2,
                         params.fovea_px, params.fovea_px);
  // Background motion over one frame interval [px per frame], eq. (10).
  const Eigen::Vector2d p = background_px_s * dt_s;
  // vision::target_motion leaves out the border of |p| px that the shift fills and throws if
  // nothing usable is left: the head moved too far in one frame for the fovea (a saccade).
  const double bx = std::ceil(std::fabs(p.x())) + 1.0, by = std::ceil(std::fabs(p.y())) + 1.0;
  if (!(bx < frame_t.cols - 4.0) || !(by < frame_t.rows - 4.0)) {
    out.status = Status::kOutOfRange;
    return out;
  }
  const cv::Rect valid(p.x() > 0 ? static_cast<int>(bx) : 0, p.y() > 0 ? static_cast<int>(by) : 0,
                       frame_t.cols - static_cast<int>(bx), frame_t.rows - static_cast<int>(by));
  const cv::Rect usable = flow.window & valid;
  const int min_side = std::max(4, flow.level_sizes_px.front());
  if (usable.width < min_side || usable.height < min_side) {
    out.status = Status::kOutOfRange;
    return out;
  }
  const vision::SingleMotion m = vision::target_motion(
      frame_t, frame_t1, frame_t2, cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y())),
      flow);
  out.conditioning = m.conditioning;
  if (!m.valid) {
    out.status = Status::kDegenerate;
    return out;
  }
  out.total_px_s = Eigen::Vector2d(m.motion_px.x, m.motion_px.y) / dt_s;  // q
  out.own_px_s = out.total_px_s - background_px_s;                        // q' = q − p
  out.status = Status::kOk;
  return out;
}

void validate(const PursuitParams& p) {
  const std::string s = "PursuitParams.";
  require(std::isfinite(p.kalman.jerk_psd) && p.kalman.jerk_psd >= 0.0, s + "kalman.jerk_psd",
          "must be finite and >= 0");
  require(positive(p.kalman.velocity_sigma), s + "kalman.velocity_sigma", "must be finite and > 0");
  require(p.kalman.gate_sigma > 0.0, s + "kalman.gate_sigma", "must be > 0 (+inf: no gate)");
  require(positive(p.initial_position_sigma_px), s + "initial_position_sigma_px", "must be > 0");
  require(positive(p.initial_velocity_sigma_px_s), s + "initial_velocity_sigma_px_s", "must be > 0");
  require(positive(p.initial_accel_sigma_px_s2), s + "initial_accel_sigma_px_s2", "must be > 0");
  require(p.command_period_ns > 0, s + "command_period_ns", "must be > 0");
  require(std::isfinite(p.pan_position_gain_per_s) && p.pan_position_gain_per_s >= 0.0,
          s + "pan_position_gain_per_s", "must be finite and >= 0");
  require(std::isfinite(p.tilt_position_gain_per_s) && p.tilt_position_gain_per_s >= 0.0,
          s + "tilt_position_gain_per_s", "must be finite and >= 0");
  require(positive(p.max_prediction_s), s + "max_prediction_s", "must be > 0");
  require(positive(p.fallback_depth_m), s + "fallback_depth_m", "must be > 0");
  validate(p.vergence);
}

std::vector<int64_t> command_stamps(int64_t from_ns, int64_t to_ns, int64_t period_ns) {
  std::vector<int64_t> out;
  if (period_ns <= 0 || to_ns <= from_ns) return out;
  int64_t k = from_ns / period_ns;  // truncates towards zero
  if (k * period_ns < from_ns) ++k;
  constexpr int64_t kMaxCommands = 100'000;  // a gap of ~17 min at 10 ms: never in practice
  for (int64_t n = 0; k * period_ns < to_ns && n < kMaxCommands; ++k, ++n) {
    out.push_back(k * period_ns);
  }
  return out;
}

PursuitController::PursuitController(const PursuitParams& params)
    : params_((validate(params), params)),
      eyes_{EyeFilters{{estimation::ConstantAccelerationKalman(params.kalman),
                        estimation::ConstantAccelerationKalman(params.kalman)}},
            EyeFilters{{estimation::ConstantAccelerationKalman(params.kalman),
                        estimation::ConstantAccelerationKalman(params.kalman)}}} {}

void PursuitController::reset() {
  for (EyeFilters& f : eyes_) {
    f = EyeFilters{{estimation::ConstantAccelerationKalman(params_.kalman),
                    estimation::ConstantAccelerationKalman(params_.kalman)}};
  }
}

bool PursuitController::initialised() const {
  return eyes_[0].initialised || eyes_[1].initialised;
}

const estimation::ConstantAccelerationKalman& PursuitController::filter(Eye eye, int axis) const {
  return eyes_[eye_index(eye)].axis[axis == 0 ? 0 : 1];
}

void PursuitController::update_eye(EyeFilters& f, int64_t stamp_ns, const EyeMeasurement& m) {
  f.has_position = m.position_valid && m.fixation_error_px.allFinite();
  if (f.has_position) f.fixation_error_px = m.fixation_error_px;
  if (!m.velocity_valid || !m.own_velocity_px_s.allFinite()) return;
  if (!f.initialised) {
    const Eigen::Matrix3d P0 = Eigen::Vector3d(params_.initial_position_sigma_px,
                                               params_.initial_velocity_sigma_px_s,
                                               params_.initial_accel_sigma_px_s2)
                                   .array()
                                   .square()
                                   .matrix()
                                   .asDiagonal();
    for (int a = 0; a < 2; ++a) {
      (void)f.axis[static_cast<std::size_t>(a)].initialise(
          Eigen::Vector3d(0.0, m.own_velocity_px_s(a), 0.0), P0);
    }
    f.initialised = true;
    f.last_stamp_ns = stamp_ns;
    return;
  }
  if (stamp_ns <= f.last_stamp_ns) {
    ++stale_;
    return;
  }
  const double dt = time::ns_to_s(stamp_ns - f.last_stamp_ns);
  for (int a = 0; a < 2; ++a) {
    (void)f.axis[static_cast<std::size_t>(a)].step(dt, m.own_velocity_px_s(a));
  }
  f.last_stamp_ns = stamp_ns;
}

void PursuitController::update(int64_t stamp_ns, const EyeMeasurement& left,
                               const EyeMeasurement& right) {
  update_eye(eyes_[0], stamp_ns, left);
  update_eye(eyes_[1], stamp_ns, right);
}

std::optional<Eigen::Vector2d> PursuitController::predicted_velocity(Eye eye,
                                                                     int64_t stamp_ns) const {
  const EyeFilters& f = eyes_[eye_index(eye)];
  if (!f.initialised) return std::nullopt;
  // seed 001 §2.3: X_{m|k} = F(t_m − t_k) X_{k|k}, held beyond max_prediction_s.
  const double dt = std::clamp(time::ns_to_s(stamp_ns - f.last_stamp_ns), 0.0,
                               params_.max_prediction_s);
  Eigen::Vector2d v;
  for (int a = 0; a < 2; ++a) {
    const std::optional<estimation::CaState> s = f.axis[static_cast<std::size_t>(a)].prediction(dt);
    if (!s) return std::nullopt;
    v(a) = s->x(1);
  }
  return v;
}

PursuitCommand PursuitController::command(int64_t stamp_ns, const kinematics::PanTiltHeadGeometry& g,
                                          const kinematics::HeadAngles& angles,
                                          double focal_px) const {
  PursuitCommand out;
  out.stamp_ns = stamp_ns;
  if (!std::isfinite(focal_px) || !std::isfinite(angles.pan_rad) || !std::isfinite(angles.tilt_rad) ||
      !std::isfinite(angles.vergence_left_rad) || !std::isfinite(angles.vergence_right_rad)) {
    out.status = Status::kNonFinite;
    return out;
  }
  if (!(focal_px > 0.0)) {
    out.status = Status::kDegenerate;
    return out;
  }
  std::optional<Eigen::Vector2d> vl = predicted_velocity(Eye::kLeft, stamp_ns);
  std::optional<Eigen::Vector2d> vr = predicted_velocity(Eye::kRight, stamp_ns);
  if (!vl && !vr) {
    out.status = Status::kEmptyInput;
    return out;
  }
  if (!vl) vl = vr;  // one eye only: it stands for both (no vergence information then)
  if (!vr) vr = vl;
  out.left_velocity_px_s = *vl;
  out.right_velocity_px_s = *vr;
  out.cyclopean_velocity_px_s = 0.5 * (*vl + *vr);  // the cyclopean eye velocity
  out.flow_disparity_x_px_s = vl->x() - vr->x();     // Δv_x of eq. (3)-(4)

  // The pan/tilt Jacobian at the fixated point of each eye, averaged (eqs. (14)-(18)).
  const VergenceDepth depth = triangulate_vergence(
      g.baseline_m, {angles.vergence_left_rad, angles.vergence_right_rad});
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    double range = params_.fallback_depth_m;
    if (depth.status == Status::kOk) {
      range = eye == Eye::kLeft ? depth.left_range_m : depth.right_range_m;
    }
    const ImageVelocity dpan = head_induced_image_velocity(
        g, angles, {.pan_rad_s = 1.0}, eye, Eigen::Vector2d::Zero(), range, focal_px);
    const ImageVelocity dtilt = head_induced_image_velocity(
        g, angles, {.tilt_rad_s = 1.0}, eye, Eigen::Vector2d::Zero(), range, focal_px);
    if (dpan.status != Status::kOk || dtilt.status != Status::kOk) {
      out.status = Status::kDegenerate;
      return out;
    }
    J.col(0) += 0.5 * dpan.px_s;
    J.col(1) += 0.5 * dtilt.px_s;
  }
  const double det = J.determinant();
  if (!(std::fabs(det) > 1e-6 * focal_px * focal_px)) {
    out.status = Status::kDegenerate;
    return out;
  }
  const Eigen::Matrix2d J_inv = J.inverse();
  // V: the neck rates under which the target's image stands still, J V = −q'_c.
  const Eigen::Vector2d V = J_inv * (-out.cyclopean_velocity_px_s);
  // Δ: the angles that bring the cyclopean fixation error to the centre, J Δ = −e_c.
  const EyeFilters& fl = eyes_[0];
  const EyeFilters& fr = eyes_[1];
  Eigen::Vector2d e_c = Eigen::Vector2d::Zero();
  if (fl.has_position && fr.has_position) {
    e_c = 0.5 * (fl.fixation_error_px + fr.fixation_error_px);
  } else if (fl.has_position) {
    e_c = fl.fixation_error_px;
  } else if (fr.has_position) {
    e_c = fr.fixation_error_px;
  }
  const Eigen::Vector2d delta = J_inv * (-e_c);
  // seed 001 §2.3: V_des = V + K_p Δ.
  out.rates.pan_rad_s = V.x() + params_.pan_position_gain_per_s * delta.x();
  out.rates.tilt_rad_s = V.y() + params_.tilt_position_gain_per_s * delta.y();
  // Vergence: eq. (9) on the filtered disparity, plus the correlation position term.
  const bool both = fl.has_position && fr.has_position;
  const Scalar verge = vergence_rate_command_rad_s(
      out.flow_disparity_x_px_s, both ? fl.fixation_error_px.x() : 0.0,
      both ? fr.fixation_error_px.x() : 0.0, focal_px, params_.vergence);
  if (!verge.ok()) {
    out.status = verge.status;
    out.rates = {};
    return out;
  }
  out.rates.vergence_left_rad_s = verge.value;
  out.rates.vergence_right_rad_s = verge.value;
  out.status = Status::kOk;
  return out;
}

}  // namespace argus::gaze
