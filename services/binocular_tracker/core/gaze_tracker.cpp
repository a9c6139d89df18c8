#include "services/binocular_tracker/core/gaze_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"
#include "common/core/time.hpp"
#include "common/vision/image.hpp"
#include "services/binocular_tracker/core/fixation.hpp"
#include "services/binocular_tracker/core/image_check.hpp"
#include "services/binocular_tracker/core/vergence.hpp"

namespace argus::gaze {

namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw usage_error(std::string("GazeTrackerParams.") + field + ": " + rule);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

bool visual(GazeState s) {
  return s == GazeState::kFixation || s == GazeState::kPursuit || s == GazeState::kVergence;
}

bool finite_head(const dynamics::HeadState& h) {
  for (const dynamics::JointState& j : h.joints) {
    if (!std::isfinite(j.position_rad) || !std::isfinite(j.velocity_rad_s)) return false;
  }
  return std::isfinite(h.lens.zoom_mm) && std::isfinite(h.lens.focus_dioptre) &&
         std::isfinite(h.lens.aperture_f_number);
}

bool good_intrinsics(const EyeIntrinsics& k) {
  return positive(k.fx_px) && positive(k.fy_px) && std::isfinite(k.cx_px) && std::isfinite(k.cy_px);
}

/// Grey CV_32FC1 in 8-bit grey-level units (common/vision/image.hpp).
cv::Mat grey(const cv::Mat& image) { return vision::to_gray_f32(image, "stereo frame"); }

HeadRates joint_rates(const dynamics::HeadState& h) {
  using dynamics::HeadJoint;
  const auto v = [&](HeadJoint j) { return h.joints[static_cast<std::size_t>(j)].velocity_rad_s; };
  return {.pan_rad_s = v(HeadJoint::kPan),
          .tilt_rad_s = v(HeadJoint::kTilt),
          .vergence_left_rad_s = v(HeadJoint::kLeftVergence),
          .vergence_right_rad_s = v(HeadJoint::kRightVergence)};
}

/// Offset [px] to add to an image-centre offset to make it an offset from the principal point.
Eigen::Vector2d principal_shift(const cv::Mat& image, const EyeIntrinsics& k) {
  return {(image.cols - 1) / 2.0 - k.cx_px, (image.rows - 1) / 2.0 - k.cy_px};
}

/// The pan/tilt Jacobian [px/s per rad/s] at the image centres, averaged over both eyes
/// (eqs. (14)-(18), as PursuitController::command). nullopt when singular.
std::optional<Eigen::Matrix2d> pan_tilt_jacobian(const kinematics::PanTiltHeadGeometry& g,
                                                 const kinematics::HeadAngles& q, double range_m,
                                                 double focal_px) {
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    const ImageVelocity dpan = head_induced_image_velocity(g, q, {.pan_rad_s = 1.0}, eye,
                                                           Eigen::Vector2d::Zero(), range_m, focal_px);
    const ImageVelocity dtilt = head_induced_image_velocity(
        g, q, {.tilt_rad_s = 1.0}, eye, Eigen::Vector2d::Zero(), range_m, focal_px);
    if (dpan.status != Status::kOk || dtilt.status != Status::kOk) return std::nullopt;
    J.col(0) += 0.5 * dpan.px_s;
    J.col(1) += 0.5 * dtilt.px_s;
  }
  if (!(std::fabs(J.determinant()) > 1e-6 * focal_px * focal_px)) return std::nullopt;
  return J;
}

/// Image velocity [px/s] in `eye` of a world point moving at `v_world`, the head still.
Eigen::Vector2d moving_point_image_velocity(const kinematics::EyePoses& poses, Eye eye,
                                            const Eigen::Vector3d& p_world,
                                            const Eigen::Vector3d& v_world, double focal_px) {
  const Eigen::Isometry3d& T =
      eye == Eye::kLeft ? poses.T_world_left_camera : poses.T_world_right_camera;
  const Eigen::Vector3d p = T.inverse() * p_world;
  const Eigen::Vector3d v = T.linear().transpose() * v_world;
  if (!(p.z() > 1e-6)) return Eigen::Vector2d::Zero();
  // seed 001 eq. (14) with the point's own velocity.
  return {focal_px * v.x() / p.z() - focal_px * v.z() * p.x() / (p.z() * p.z()),
          focal_px * v.y() / p.z() - focal_px * v.z() * p.y() / (p.z() * p.z())};
}

cv::Mat crop(const cv::Mat& image, const Eigen::Vector2d& centre_offset_px, int side) {
  const double cx = (image.cols - 1) / 2.0 + centre_offset_px.x();
  const double cy = (image.rows - 1) / 2.0 + centre_offset_px.y();
  const int x0 = static_cast<int>(std::lround(cx - (side - 1) / 2.0));
  const int y0 = static_cast<int>(std::lround(cy - (side - 1) / 2.0));
  const cv::Rect r = cv::Rect(x0, y0, side, side) & cv::Rect(0, 0, image.cols, image.rows);
  if (r.width <= 0 || r.height <= 0) return {};
  return image(r).clone();
}

}  // namespace

void validate(const GazeTrackerParams& p) {
  require(p.frame_period_ns > 0, "frame_period_ns", "must be > 0");
  require(positive(p.zoom_mm), "zoom_mm", "must be finite and > 0");
  require(std::isfinite(p.fixation_position_gain_per_s) && p.fixation_position_gain_per_s >= 0.0,
          "fixation_position_gain_per_s", "must be finite and >= 0");
  require(std::isfinite(p.fixation_vergence_gain_per_s) && p.fixation_vergence_gain_per_s >= 0.0,
          "fixation_vergence_gain_per_s", "must be finite and >= 0");
  require(std::isfinite(p.template_refresh_score) && p.template_refresh_score <= 1.0,
          "template_refresh_score", "must be <= 1");
  require(positive(p.max_vertical_disparity_px), "max_vertical_disparity_px", "must be > 0");
  require(positive(p.max_disparity_jump_px), "max_disparity_jump_px", "must be > 0");
  require(positive(p.flow_check_px_s), "flow_check_px_s", "must be finite and > 0");
  require(positive(p.target_width_m), "target_width_m", "must be finite and > 0");
  require(positive(p.cue_max_age_s), "cue_max_age_s", "must be finite and > 0");
  require(positive(p.aperture_reached_tolerance), "aperture_reached_tolerance", "must be > 0");
  require(std::isfinite(p.aperture_roi_fraction) && p.aperture_roi_fraction > 0.0 &&
              p.aperture_roi_fraction <= 1.0,
          "aperture_roi_fraction", "must be in (0, 1]");
  require(p.fovea_crop_px >= 8, "fovea_crop_px", "must be >= 8");
  require(p.aperture_tracking_every_n_frames >= 0, "aperture_tracking_every_n_frames", "must be >= 0");
  require(p.aperture_tracking_max_step > 0.0, "aperture_tracking_max_step", "must be > 0");
}

GazeTracker::GazeTracker(const GazeTrackerSetup& setup)
    : setup_((validate(setup.gaze), validate(setup.tracker), dynamics::validate(setup.head), setup)),
      machine_(setup.gaze.state),
      pursuit_(setup.gaze.pursuit),
      cross_checker_(setup.gaze.cross_check),
      aperture_(setup.gaze.aperture),
      world_track_(setup.tracker.world_track) {
  validate(setup.gaze.saccade);
  validate(setup.gaze.fixation);
  validate(setup.gaze.target_motion);
  validate(setup.gaze.auto_focus);
  require(setup.tracker.template_refresh_score > setup.gaze.fixation.min_score,
          "template_refresh_score", "must be > FixationParams.min_score");
  const dynamics::LensAxisParams& zoom = setup.head.lens.zoom_mm;
  require(setup.tracker.zoom_mm >= zoom.min && setup.tracker.zoom_mm <= zoom.max, "zoom_mm",
          "must be inside the head's zoom range");
  require(setup.tracker.frame_period_ns % setup.gaze.pursuit.command_period_ns == 0,
          "frame_period_ns", "must be a multiple of PursuitParams.command_period_ns");
  if (!(setup.geometry.baseline_m > 0.0) || !setup.geometry.T_world_base.matrix().allFinite()) {
    throw usage_error("GazeTrackerSetup.geometry: baseline must be > 0 and the base pose finite");
  }
  aperture_target_ = setup.head.lens.aperture_f_number.min;
}

void GazeTracker::cue(const IntruderCue& c) {
  ++counters_.cues;
  if (!c.ground_m.allFinite() || !c.ground_velocity_mps.allFinite()) {
    ++counters_.ignored_cues;
    return;
  }
  // While a target is tracked, only its own cues count (cross-check, re-acquire).
  if (machine_.state() != GazeState::kWaiting && track_id_ != 0 && c.track_id != track_id_) {
    ++counters_.ignored_cues;
    return;
  }
  if (cue_ && c.stamp_ns < cue_->stamp_ns) {  // out of order: keep the newer one
    ++counters_.ignored_cues;
    return;
  }
  cue_ = c;
}

void GazeTracker::reset_vision(bool keep_filters) {
  history_.clear();
  errors_valid_ = false;
  visual_frames_ = 0;
  if (!keep_filters) have_disparity_ = false;
  refused_in_a_row_ = 0;
  if (!keep_filters) {
    template_.release();
    left_error_ = right_error_ = Eigen::Vector2d::Zero();
    pursuit_.reset();
    world_track_ = estimation::AlphaBetaFilter(setup_.tracker.world_track);
    cross_checker_.reset();
    last_range_m_ = 0.0;
  } else {
    left_error_ = right_error_ = Eigen::Vector2d::Zero();  // the µsaccade aims at the target
  }
}

void GazeTracker::start_saccade(const SaccadePlan& plan, const dynamics::HeadState& head) {
  plan_ = plan;
  have_plan_ = plan.usable();
  if (!have_plan_) return;
  // Focus on the saccade's aim while the head moves. seed 001 §3.3 focuses from the
  // triangulated depth, which the frames after the saccade do not have until the fixation
  // (before, the lens stayed where it was through the saccade and the fixation: at infinity in
  // deploy/surveillance, 0.12 dpt off a target at 8 m, the edge of the depth of field at f/2.8);
  // the aim is known now, and the lens (1.2 dpt/s) moves while the head does. The ranges from
  // the eyes where they are now (they move by centimetres in a saccade; the field is metres deep).
  const kinematics::EyePoses eyes = kinematics::eye_poses(setup_.geometry, head_angles(head));
  VergenceDepth aim;  // auto_focus reads the two lens-target ranges of eq. (22) only
  aim.status = Status::kOk;
  aim.left_range_m = (plan.aim_world - eyes.T_world_left_camera.translation()).norm();
  aim.right_range_m = (plan.aim_world - eyes.T_world_right_camera.translation()).norm();
  const FocusTargets ft = auto_focus(setup_.focus_depth_model, aim, setup_.tracker.zoom_mm, setup_.gaze.auto_focus);
  if (ft.status == Status::kOk || ft.status == Status::kOutOfRange) focus_target_ = 0.5 * (ft.left + ft.right);
}

std::optional<Eigen::Vector3d> GazeTracker::predicted_target(int64_t stamp_ns,
                                                             Eigen::Vector3d* velocity) const {
  if (!world_track_.initialised()) return std::nullopt;
  const double dt = std::clamp(time::ns_to_s(stamp_ns - last_track_stamp_ns_), 0.0,
                               setup_.gaze.pursuit.max_prediction_s);
  const Eigen::Vector2d xy = world_track_.predict_position(dt);
  if (velocity != nullptr) {
    *velocity = Eigen::Vector3d(world_track_.velocity().x(), world_track_.velocity().y(), 0.0);
  }
  return Eigen::Vector3d(xy.x(), xy.y(), target_z_m_);
}

bool GazeTracker::measure_flow(const EyeIntrinsics& lk, const EyeIntrinsics& rk, double range_m,
                               GazeStatus* status) {
  if (history_.size() < 3) return false;
  const EyeFrame& a = history_[0];
  const EyeFrame& b = history_[1];
  const EyeFrame& c = history_[2];
  const double dt = time::ns_to_s(c.stamp_ns - a.stamp_ns) / 2.0;
  const kinematics::HeadAngles q = head_angles(b.head);
  const HeadRates rates = joint_rates(b.head);
  // The flow compares grey levels across the three frames (eq. (10) differences them): frames
  // taken at different apertures differ in brightness everywhere and would read as motion.
  // Across an aperture change the velocity is not measured (the filters predict).
  const double tol = setup_.tracker.aperture_reached_tolerance;
  const double ap = a.head.lens.aperture_f_number;
  const bool same_exposure = std::fabs(b.head.lens.aperture_f_number - ap) <= tol &&
                             std::fabs(c.head.lens.aperture_f_number - ap) <= tol;
  if (!same_exposure) ++counters_.exposure_changes;
  std::array<EyeMeasurement, 2> m{};
  std::array<Eigen::Vector2d, 2> ncc_own{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<bool, 2> ncc_valid{false, false};
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    const bool left = eye == Eye::kLeft;
    const double f = left ? lk.fx_px : rk.fx_px;
    // Background (head-induced) motion at the fovea centre, eqs. (14)-(18).
    const ImageVelocity p =
        head_induced_image_velocity(setup_.geometry, q, rates, eye, Eigen::Vector2d::Zero(),
                                    range_m, f);
    if (p.status != Status::kOk) continue;
    if (!same_exposure) {
      EyeMeasurement& e = m[left ? 0 : 1];
      e.position_valid = errors_valid_;
      e.fixation_error_px = left ? left_error_ : right_error_;
      continue;
    }
    const TargetImageMotion t =
        left ? target_image_velocity(a.left, b.left, c.left, p.px_s, dt, setup_.gaze.target_motion)
             : target_image_velocity(a.right, b.right, c.right, p.px_s, dt,
                                     setup_.gaze.target_motion);
    EyeMeasurement& e = m[left ? 0 : 1];
    if (t.status == Status::kOk) {
      e.velocity_valid = true;
      e.own_velocity_px_s = t.own_px_s;  // q' = q − p
    } else {
      ++counters_.flow_failures;
    }
    // The correlation's rate over the same frames: ė = q, so q'_ncc = ė − p (checked below).
    if (a.errors_valid && c.errors_valid && dt > 0.0) {
      const Eigen::Vector2d e_dot =
          ((left ? c.left_error : c.right_error) - (left ? a.left_error : a.right_error)) / (2.0 * dt);
      ncc_own[left ? 0 : 1] = e_dot - p.px_s;
      ncc_valid[left ? 0 : 1] = ncc_own[left ? 0 : 1].allFinite();
    }
    e.position_valid = errors_valid_;
    e.fixation_error_px = left ? left_error_ : right_error_;
  }
  // The flow checked against the correlation (flow_check_px_s). Where an eye's flow has no
  // estimate, its q'_ncc stands for it. Vertically, per eye: a flow that differs from q'_ncc
  // by more than the check is replaced by it. Horizontally, on the two quantities the head
  // reads: the flow disparity (the vergence) and the eyes' mean (the pan); each that differs
  // from the correlation's by more than the check is replaced by it, the other kept.
  for (std::size_t k = 0; k < 2; ++k) {
    if (ncc_valid[k] && !m[k].velocity_valid) {
      m[k].velocity_valid = true;
      m[k].own_velocity_px_s = ncc_own[k];
    }
  }
  bool overruled = false;
  for (std::size_t k = 0; k < 2; ++k) {
    if (!ncc_valid[k] || std::fabs(ncc_own[k].y() - m[k].own_velocity_px_s.y()) <= setup_.tracker.flow_check_px_s) {
      continue;
    }
    m[k].own_velocity_px_s.y() = ncc_own[k].y();
    overruled = true;
  }
  if (ncc_valid[0] && ncc_valid[1] && m[0].velocity_valid && m[1].velocity_valid) {
    // The flow disparity (what the vergence follows) against the correlation's: a flow that
    // read the background beside the walker in one eye (measured: 217 and 82 px/s in the two
    // eyes while the walker moved at 150 px/s in both) would verge the eyes off the target,
    // and the correlation corrects the vergence only every n-th frame.
    const double flow_disparity = m[0].own_velocity_px_s.x() - m[1].own_velocity_px_s.x();
    const double ncc_disparity = ncc_own[0].x() - ncc_own[1].x();
    if (std::fabs(flow_disparity - ncc_disparity) > setup_.tracker.flow_check_px_s) {
      const double mean = 0.5 * (m[0].own_velocity_px_s.x() + m[1].own_velocity_px_s.x());
      m[0].own_velocity_px_s.x() = mean + 0.5 * ncc_disparity;
      m[1].own_velocity_px_s.x() = mean - 0.5 * ncc_disparity;
      overruled = true;
    }
    const double shift = 0.5 * (ncc_own[0].x() + ncc_own[1].x()) -
                         0.5 * (m[0].own_velocity_px_s.x() + m[1].own_velocity_px_s.x());
    if (std::fabs(shift) > setup_.tracker.flow_check_px_s) {
      m[0].own_velocity_px_s.x() += shift;
      m[1].own_velocity_px_s.x() += shift;
      overruled = true;
    }
  }
  if (overruled) ++counters_.flow_overruled;
  // The flow over frames t−2 … t measures the motion at t−1.
  pursuit_.update(b.stamp_ns, m[0], m[1]);
  status->left_flow_px_s = m[0].own_velocity_px_s;
  status->right_flow_px_s = m[1].own_velocity_px_s;
  return m[0].velocity_valid && m[1].velocity_valid;
}

HeadRates GazeTracker::fixation_rates(int64_t stamp_ns, const StereoFrame& frame,
                                      double focal_px) const {
  HeadRates out;
  const kinematics::HeadAngles q = head_angles(frame.head);
  const double range = last_range_m_ > 0.0 ? last_range_m_ : setup_.gaze.pursuit.fallback_depth_m;
  const std::optional<Eigen::Matrix2d> J = pan_tilt_jacobian(setup_.geometry, q, range, focal_px);
  if (!J) return out;
  const Eigen::Matrix2d J_inv = J->inverse();
  // V: the target's own image motion, from the pursuit filters once they have measured it,
  // before that from the world prediction (cue or α-β track) projected into the eyes.
  Eigen::Vector2d q_c = Eigen::Vector2d::Zero();
  double flow_disparity = 0.0;
  const std::optional<Eigen::Vector2d> vl = pursuit_.predicted_velocity(Eye::kLeft, stamp_ns);
  const std::optional<Eigen::Vector2d> vr = pursuit_.predicted_velocity(Eye::kRight, stamp_ns);
  if (vl && vr) {
    q_c = 0.5 * (*vl + *vr);
    flow_disparity = vl->x() - vr->x();
  } else {
    Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
    std::optional<Eigen::Vector3d> p = predicted_target(stamp_ns, &v_world);
    if (!p && cue_) {
      const double dt = time::ns_to_s(stamp_ns - cue_->stamp_ns);
      const Eigen::Vector2d g = cue_->ground_m + dt * cue_->ground_velocity_mps;
      p = Eigen::Vector3d(g.x(), g.y(), setup_.gaze.saccade.aim_height_m);
      v_world = Eigen::Vector3d(cue_->ground_velocity_mps.x(), cue_->ground_velocity_mps.y(), 0.0);
    }
    if (p) {
      const kinematics::EyePoses poses = kinematics::eye_poses(setup_.geometry, q);
      const Eigen::Vector2d ql = moving_point_image_velocity(poses, Eye::kLeft, *p, v_world, focal_px);
      const Eigen::Vector2d qr = moving_point_image_velocity(poses, Eye::kRight, *p, v_world, focal_px);
      q_c = 0.5 * (ql + qr);
      flow_disparity = ql.x() - qr.x();
    }
  }
  const Eigen::Vector2d V = J_inv * (-q_c);
  const Eigen::Vector2d e_c = errors_valid_ ? Eigen::Vector2d(0.5 * (left_error_ + right_error_))
                                            : Eigen::Vector2d::Zero();
  const Eigen::Vector2d delta = J_inv * (-e_c);
  const double k = setup_.tracker.fixation_position_gain_per_s;
  out.pan_rad_s = V.x() + k * delta.x();   // seed 001 §2.3: V_des = V + K_p Δ
  out.tilt_rad_s = V.y() + k * delta.y();
  VergenceParams vp = setup_.gaze.pursuit.vergence;
  vp.position_gain_per_s = setup_.tracker.fixation_vergence_gain_per_s;
  const Scalar verge = vergence_rate_command_rad_s(flow_disparity,
                                                   errors_valid_ ? left_error_.x() : 0.0,
                                                   errors_valid_ ? right_error_.x() : 0.0,
                                                   focal_px, vp);
  if (verge.ok()) out.vergence_left_rad_s = out.vergence_right_rad_s = verge.value;
  return out;
}

std::vector<TimedHeadCommand> GazeTracker::commands(const StereoFrame& frame, double focal_px,
                                                    const dynamics::LensCommand& lens) {
  std::vector<TimedHeadCommand> out;
  const std::vector<int64_t> stamps =
      command_stamps(frame.stamp_ns, frame.stamp_ns + setup_.tracker.frame_period_ns,
                     setup_.gaze.pursuit.command_period_ns);
  const GazeState s = machine_.state();
  const kinematics::HeadAngles q = head_angles(frame.head);
  const int n = setup_.gaze.pursuit.vergence.correlation_every_n_frames;
  // seed 001 §2.3: the correlation corrects the vergence on every n-th frame only.
  const bool correlation_frame = errors_valid_ && visual_frames_ > 0 && visual_frames_ % n == 0;
  for (int64_t t : stamps) {
    TimedHeadCommand c;
    c.stamp_ns = t;
    c.command.lens = lens;
    auto velocity = [&](const HeadRates& r) {
      const std::array<double, 4> v{r.pan_rad_s, r.tilt_rad_s, r.vergence_left_rad_s,
                                    r.vergence_right_rad_s};
      for (std::size_t j = 0; j < v.size(); ++j) {
        c.command.joints[j] = {dynamics::JointMode::kVelocity, v[j]};
      }
    };
    switch (s) {
      case GazeState::kWaiting:
        velocity(HeadRates{});  // stop and hold where the head is
        break;
      case GazeState::kSaccade:
      case GazeState::kMicroSaccade:
        if (have_plan_) {
          c.command.joints = plan_.command.joints;  // position control of every joint (§2.2)
        } else {
          velocity(HeadRates{});
        }
        break;
      case GazeState::kFixation:
        velocity(fixation_rates(t, frame, focal_px));
        break;
      case GazeState::kPursuit:
      case GazeState::kVergence: {
        const PursuitCommand pc = pursuit_.command(t, setup_.geometry, q, focal_px);
        if (pc.status != Status::kOk) {
          velocity(fixation_rates(t, frame, focal_px));
          break;
        }
        HeadRates r = pc.rates;
        // Vergence: eq. (9) on the filtered flow disparity, plus the correlation correction on
        // the n-th frames with n times the gain (the same mean gain).
        VergenceParams vp = setup_.gaze.pursuit.vergence;
        vp.position_gain_per_s *= n;
        const Scalar verge = vergence_rate_command_rad_s(
            pc.flow_disparity_x_px_s, correlation_frame ? left_error_.x() : 0.0,
            correlation_frame ? right_error_.x() : 0.0, focal_px, vp);
        if (verge.ok()) r.vergence_left_rad_s = r.vergence_right_rad_s = verge.value;
        velocity(r);
        break;
      }
    }
    out.push_back(c);
  }
  return out;
}

GazeOutput GazeTracker::step(const StereoFrame& frame) {
  GazeOutput out;
  ++counters_.frames;
  GazeStatus& st = out.status;
  st.stamp_ns = frame.stamp_ns;
  st.state = machine_.state();
  st.track_id = track_id_;
  const bool images_ok = check_image(frame.left) == Status::kOk &&
                         check_image(frame.right) == Status::kOk &&
                         frame.left.size() == frame.right.size() &&
                         frame.left.cols >= setup_.gaze.target_motion.fovea_px &&
                         frame.left.rows >= setup_.gaze.target_motion.fovea_px;
  if (!images_ok || !finite_head(frame.head) || !good_intrinsics(frame.left_camera) ||
      !good_intrinsics(frame.right_camera)) {
    ++counters_.bad_frames;
    return out;
  }
  st.frame_ok = true;
  const double f = 0.5 * (frame.left_camera.fx_px + frame.right_camera.fx_px);
  const kinematics::HeadAngles q = head_angles(frame.head);
  const GazeState before = machine_.state();
  const FixationParams& fp = setup_.gaze.fixation;

  GazeInputs in;
  in.stamp_ns = frame.stamp_ns;
  const bool fresh_cue = cue_ && frame.stamp_ns >= cue_->stamp_ns &&
                         time::ns_to_s(frame.stamp_ns - cue_->stamp_ns) <= setup_.tracker.cue_max_age_s;
  in.target_cued = before == GazeState::kWaiting && fresh_cue;
  if (before == GazeState::kSaccade || before == GazeState::kMicroSaccade) {
    in.saccade_complete = have_plan_ && saccade_complete(frame.head, plan_.angles, setup_.gaze.saccade);
  }

  // Vision: only in the visual states, and on the frame where a saccade settles (below).
  cv::Mat lg, rg;
  VergenceDepth depth;
  VergenceAngles target_angles;
  auto vision = [&]() {
    lg = grey(frame.left);
    rg = grey(frame.right);
    ++visual_frames_;
    history_.push_back({frame.stamp_ns, lg, rg, frame.head});
    if (history_.size() > 3) history_.erase(history_.begin());
    if (template_.empty()) {
      // After a gross saccade: the target is what moves near where the saccade looked
      // (acquire_moving_target), between the settle frame and the next.
      left_error_ = right_error_ = Eigen::Vector2d::Zero();
      if (history_.size() < 2) return;
      const EyeFrame& previous = history_[history_.size() - 2];
      // Across an aperture step the brightness change would read as motion everywhere: the
      // previous frame is brought to this frame's exposure first, the light through the lens
      // going as 1/N² (seed 001 §3.1's aperture; the lens holds it through a saccade, but the
      // climber may take a small step in Fixation). Only small steps: across a larger one the
      // highlights saturate differently (measured: a 0.81 ratio left the whole band moved).
      const double n_prev = previous.head.lens.aperture_f_number, n_now = frame.head.lens.aperture_f_number;
      const double exposure_ratio = n_prev > 0.0 && n_now > 0.0 ? (n_prev / n_now) * (n_prev / n_now) : 0.0;
      const bool same_exposure = exposure_ratio >= 0.9 && exposure_ratio <= 1.11;
      const kinematics::EyePoses poses = kinematics::eye_poses(setup_.geometry, q);
      const Eigen::Vector3d eyes =
          0.5 * (poses.T_world_left_camera.translation() + poses.T_world_right_camera.translation());
      const double range = have_plan_ ? (plan_.aim_world - eyes).norm() : setup_.gaze.pursuit.fallback_depth_m;
      // The background's shift between the two frames, from the two head states: the point
      // `range` ahead of the left eye now, seen from its pose of the previous frame, lands on
      // the centre (previous pixel x − shift → x). Not the joint rates times the frame time:
      // the head accelerates while it takes up the target after a saccade (measured: 10 px per
      // frame at 1.7 m/s, the rates' estimate several px off, and the whole band then read as
      // motion and the target was not found).
      const kinematics::EyePoses earlier = kinematics::eye_poses(setup_.geometry, head_angles(previous.head));
      const Eigen::Vector3d seen = earlier.T_world_left_camera.inverse() *
                                   (poses.T_world_left_camera * Eigen::Vector3d(0.0, 0.0, range));
      const Eigen::Vector2d shift = seen.z() > 1e-6 ? Eigen::Vector2d(-frame.left_camera.fx_px * seen.x() / seen.z(),
                                                                      -frame.left_camera.fy_px * seen.y() / seen.z())
                                                    : Eigen::Vector2d::Zero();
      TargetAcquisition acq;
      if (same_exposure) {
        cv::Mat before_exposure = previous.left;
        if (std::fabs(exposure_ratio - 1.0) > 1e-9) previous.left.convertTo(before_exposure, -1, exposure_ratio);
        acq = acquire_moving_target(before_exposure, lg, shift,
                                    2.0 * frame.left_camera.fx_px * setup_.tracker.target_width_m / range, fp);
      }
      Eigen::Vector2d at(acq.status == Status::kOk ? acq.offset_x_px : 0.0, 0.0);
      cv::Mat t = fovea_template(lg, fp, at, template_width(lg, at, fp));
      if (t.empty()) {  // too near the image's edge: where the saccade looked
        at = Eigen::Vector2d::Zero();
        t = fovea_template(lg, fp, at, template_width(lg, at, fp));
      }
      if (t.empty()) return;
      template_ = t;
      ++(acq.status == Status::kOk && !at.isZero() ? counters_.acquired_by_motion : counters_.acquired_at_centre);
      left_error_ = right_error_ = at;
    }
    if (template_.empty()) return;
    // seed 001 §2.2: grey-level cross-correlation in both eyes, near the last position.
    const FixationMeasurement ml = measure_fixation(lg, template_, left_error_, fp);
    const FixationMeasurement mr = measure_fixation(rg, template_, right_error_, fp);
    st.left_score = ml.score;
    st.right_score = mr.score;
    errors_valid_ = ml.status == Status::kOk && mr.status == Status::kOk;
    if (errors_valid_) {
      // The target's vergence (the sum of the angles of the rays through it, in px), not the
      // image disparity: the eyes verge between frames (in Fixation fast, measured 3 px per
      // frame), which changes the image disparity but not the target's.
      VergenceAngles rays;
      const double exl = ml.error_px.x() + principal_shift(frame.left, frame.left_camera).x();
      const double exr = mr.error_px.x() + principal_shift(frame.right, frame.right_camera).x();
      const bool rays_ok =
          target_vergence({q.vergence_left_rad, q.vergence_right_rad}, exl, exr, f, &rays) == Status::kOk;
      if (!rays_ok) have_disparity_ = false;  // nothing to compare with: the jump check restarts
      const double disparity = rays_ok ? f * (rays.left_rad + rays.right_rad) : 0.0;
      // The jump allowed grows with the frames since the last accepted pair: the reference
      // ages while matches are refused, and a fixed bound against a stale one refused every
      // later pair until the target was lost (measured: 13 frames of scores > 0.87 refused).
      const double allowed = setup_.tracker.max_disparity_jump_px * static_cast<double>(1 + refused_in_a_row_);
      errors_valid_ =
          std::fabs(ml.error_px.y() - mr.error_px.y()) <= setup_.tracker.max_vertical_disparity_px &&
          (!have_disparity_ || std::fabs(disparity - last_disparity_px_) <= allowed);
      if (errors_valid_) {
        have_disparity_ = rays_ok;
        last_disparity_px_ = disparity;
        refused_in_a_row_ = 0;
      } else {
        ++counters_.inconsistent_matches;
        ++refused_in_a_row_;
      }
    }
    if (!errors_valid_) return;
    left_error_ = ml.error_px;
    right_error_ = mr.error_px;
    history_.back().errors_valid = true;
    history_.back().left_error = ml.error_px;
    history_.back().right_error = mr.error_px;
    // Not across an aperture change: a brighter (partly saturated) view scores low for a
    // moment, and a template re-cut then would hold the saturated look.
    const bool steady_exposure = std::fabs(frame.head.lens.aperture_f_number - previous_aperture_) <=
                                 setup_.tracker.aperture_reached_tolerance;
    if (ml.score < setup_.tracker.template_refresh_score && steady_exposure) {
      const cv::Point2f c(static_cast<float>((lg.cols - 1) / 2.0 + ml.error_px.x()),
                          static_cast<float>((lg.rows - 1) / 2.0 + ml.error_px.y()));
      const cv::Point2f cr(static_cast<float>((rg.cols - 1) / 2.0 + mr.error_px.x()),
                           static_cast<float>((rg.rows - 1) / 2.0 + mr.error_px.y()));
      // As wide as it needs to be where the target is now (it grows as the walker comes near).
      const cv::Size size(template_width(lg, ml.error_px, fp), template_.rows);
      cv::Mat tl, tr;
      cv::getRectSubPix(lg, size, c, tl);
      cv::getRectSubPix(rg, size, cr, tr);
      cv::addWeighted(tl, 0.5, tr, 0.5, 0.0, template_);
      ++counters_.template_refreshes;
    }
  };
  if (visual(before)) vision();

  // Geometry of the target from the NCC errors (offsets from the principal point).
  const Eigen::Vector2d el = left_error_ + principal_shift(frame.left, frame.left_camera);
  const Eigen::Vector2d er = right_error_ + principal_shift(frame.right, frame.right_camera);
  bool point_ok = false;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  if (visual(before) && errors_valid_) {
    st.target_visible = true;
    st.left_error_px = el;
    st.right_error_px = er;
    const VergenceAngles joints{q.vergence_left_rad, q.vergence_right_rad};
    if (target_vergence(joints, el.x(), er.x(), f, &target_angles) == Status::kOk) {
      depth = triangulate_vergence(setup_.geometry.baseline_m, target_angles);  // eq. (21)-(22)
    }
    if (depth.status == Status::kOk) {
      // The point in the neck frame: (eye_forward + D, y, z); z from each eye's elevation
      // (camera y = −neck z) times its horizontal range D_left / D_right of eq. (22).
      const double zl = -el.y() / std::hypot(el.x(), f) * depth.left_range_m;
      const double zr = -er.y() / std::hypot(er.x(), f) * depth.right_range_m;
      const Eigen::Vector3d p_neck(setup_.geometry.eye_forward_m + depth.point_m.x(),
                                   depth.point_m.y(), 0.5 * (zl + zr));
      const kinematics::EyePoses poses = kinematics::eye_poses(setup_.geometry, q);
      p_world = poses.T_world_neck * p_neck;
      point_ok = p_world.allFinite();
    }
    const Scalar a = view_angle_from_image_rad(el, er, f);
    in.alpha_rad = a.ok() ? a.value : std::numeric_limits<double>::quiet_NaN();
    st.alpha_rad = a.ok() ? a.value : 0.0;
  }
  if (point_ok) {
    st.position_valid = true;
    st.target_world_m = p_world;
    st.target_base_m = setup_.geometry.T_world_base.inverse() * p_world;
    st.depth_m = depth.depth_m;
    last_range_m_ = 0.5 * (depth.left_range_m + depth.right_range_m);
    target_z_m_ = p_world.z();
    const Eigen::Vector2d xy = p_world.head<2>();
    if (!world_track_.initialised()) {
      world_track_.initialise(xy, cue_ ? cue_->ground_velocity_mps : Eigen::Vector2d::Zero());
    } else {
      (void)world_track_.update(time::ns_to_s(frame.stamp_ns - last_track_stamp_ns_), xy);
    }
    last_track_stamp_ns_ = frame.stamp_ns;
    // seed 001 §3.3: focus from the lens-target distances of eq. (22), one lens for both eyes.
    const FocusTargets ft = auto_focus(setup_.focus_depth_model, depth, setup_.tracker.zoom_mm,
                                       setup_.gaze.auto_focus);
    if (ft.status == Status::kOk || ft.status == Status::kOutOfRange) {
      focus_target_ = 0.5 * (ft.left + ft.right);
    }
    // seed 001 §2.1: cross-check with the surveillance tracker's position of the same stamp.
    if (cue_ && cue_->stamp_ns == frame.stamp_ns && cue_->track_id == track_id_) {
      CrossCheckResult cc = cross_checker_.check(p_world, cue_->ground_m);
      if (cc.status == Status::kOk && cross_checker_.flagged()) {
        // The followed track has disagreed long enough to re-acquire it. Another track of this
        // stamp where the head's target is: the same person as another track of the tracker
        // (measured: the intrusion raised by a track of a walker's upper body 3.4 m behind
        // them, the head on the walker re-acquiring that empty spot again and again). The
        // nearest agreeing track is followed from now on, instead of the saccade.
        const double limit = setup_.gaze.cross_check.max_distance_m;
        const std::pair<uint32_t, Eigen::Vector2d>* best = nullptr;
        double best_d = limit;
        for (const auto& other : cue_->others) {
          if (other.first == track_id_) continue;
          const CrossCheckResult o = cross_check(p_world, other.second, limit);
          if (o.status == Status::kOk && !o.disagree && o.distance_m <= best_d) {
            best = &other;
            best_d = o.distance_m;
          }
        }
        if (best != nullptr) {
          track_id_ = best->first;
          cue_->track_id = best->first;
          cue_->ground_m = best->second;
          cross_checker_.reset();
          ++counters_.track_handovers;
          cc = cross_check(p_world, cue_->ground_m, limit);
        }
      }
      st.cross_checked = cc.status == Status::kOk;
      st.cross_check_distance_m = cc.distance_m;
    }
  }
  if (visual(before)) {
    st.flow_valid = measure_flow(frame.left_camera, frame.right_camera,
                                 last_range_m_ > 0.0 ? last_range_m_
                                                     : setup_.gaze.pursuit.fallback_depth_m,
                                 &st);
  }
  {
    const std::optional<Eigen::Vector2d> vl = pursuit_.predicted_velocity(Eye::kLeft, frame.stamp_ns);
    const std::optional<Eigen::Vector2d> vr = pursuit_.predicted_velocity(Eye::kRight, frame.stamp_ns);
    if (vl && vr) {
      st.flow_disparity_x_px_s = vl->x() - vr->x();
      st.left_filtered_px_s = *vl;
      st.right_filtered_px_s = *vr;
    }
  }
  in.flow_disparity_x_px_s = st.flow_disparity_x_px_s;
  if (point_ok) {
    const Scalar ttc = time_to_contact_s(st.flow_disparity_x_px_s,  // seed 001 eq. (5)
                                         0.5 * (target_angles.left_rad + target_angles.right_rad),
                                         f, setup_.gaze.pursuit.vergence);
    st.ttc_valid = ttc.ok();
    st.time_to_contact_s = ttc.ok() ? ttc.value : 0.0;
  }
  in.target_visible = st.target_visible;
  in.left_error_px = el;
  in.right_error_px = er;
  st.cross_check_flagged = cross_checker_.flagged();
  in.cross_check_failed = cross_checker_.flagged() && fresh_cue;

  const GazeStep gs = machine_.step(in);
  out.transition = gs.transition;
  if (gs.transition) {
    const GazeTransition& tr = *gs.transition;
    switch (tr.to) {
      case GazeState::kSaccade: {  // cued, or re-acquire after a failed cross-check
        // The lens holds its aperture through the saccade: still closing on the climber's last
        // target when the head settles, it would change the light between the two frames the
        // target is acquired from (measured: f/2.76 → f/3.06, the whole band read as motion).
        aperture_target_ = frame.head.lens.aperture_f_number;
        track_id_ = cue_ ? cue_->track_id : 0;
        reset_vision(false);
        const double dt = time::ns_to_s(frame.stamp_ns - cue_->stamp_ns);
        const Eigen::Vector2d g = cue_->ground_m + dt * cue_->ground_velocity_mps;
        start_saccade(plan_saccade_to_ground(setup_.geometry, setup_.head, frame.head, g,
                                             cue_->ground_velocity_mps, setup_.gaze.saccade),
                      frame.head);
        break;
      }
      case GazeState::kMicroSaccade: {
        aperture_target_ = frame.head.lens.aperture_f_number;  // as for a gross saccade
        // seed 001 §2.4: no vision during the µsaccade; the target predicted across it.
        // The aim: this frame's triangulated point when there is one (it is measured now),
        // else the α-β prediction; the lead from the α-β velocity.
        Eigen::Vector3d v = Eigen::Vector3d::Zero();
        std::optional<Eigen::Vector3d> p = predicted_target(frame.stamp_ns, &v);
        if (point_ok) p = p_world;
        reset_vision(true);
        if (p) {
          start_saccade(plan_saccade_to_point(setup_.geometry, setup_.head, frame.head, *p, v,
                                              setup_.gaze.saccade),
                        frame.head);
        } else {
          have_plan_ = false;
        }
        break;
      }
      case GazeState::kFixation:
        history_.clear();
        visual_frames_ = 0;
        vision();  // the head has settled: this frame is the first one with vision
        if (errors_valid_) {
          st.target_visible = true;
          st.left_error_px = left_error_ + principal_shift(frame.left, frame.left_camera);
          st.right_error_px = right_error_ + principal_shift(frame.right, frame.right_camera);
        }
        break;
      case GazeState::kWaiting:
        reset_vision(false);
        have_plan_ = false;
        track_id_ = 0;
        cue_.reset();  // a new intrusion has to be cued afresh
        break;
      case GazeState::kPursuit:
      case GazeState::kVergence:
        break;
    }
  }
  st.state = machine_.state();
  st.track_id = track_id_;

  // seed 001 §3.1: aperture hill climbing as a background process, whenever the lens has
  // reached the last aperture target. In the background it must not disturb the vision: every
  // step changes the brightness of the whole image, which the flow reads as motion. So it
  // climbs freely while Waiting, not during a (µ)saccade (the view sweeps: the variance says
  // nothing about the light), and while the target is tracked only on every
  // aperture_tracking_every_n_frames-th frame (the flow skips that one frame, measure_flow).
  if (counters_.frames == 1) aperture_target_ = frame.head.lens.aperture_f_number;
  const GazeState now = machine_.state();
  const int every = setup_.tracker.aperture_tracking_every_n_frames;
  // Not before the target is acquired: the frame a saccade settles on and the next are
  // differenced (acquire_moving_target), and a step between them changes the light everywhere.
  const bool climb = now == GazeState::kWaiting ||
                     ((now == GazeState::kFixation || now == GazeState::kPursuit || now == GazeState::kVergence) &&
                      !template_.empty() && every > 0 && counters_.frames % static_cast<uint64_t>(every) == 0);
  if (climb && std::fabs(frame.head.lens.aperture_f_number - aperture_target_) <=
                   setup_.tracker.aperture_reached_tolerance) {
    const double fr = setup_.tracker.aperture_roi_fraction;
    const int rw = std::max(1, static_cast<int>(frame.left.cols * fr));
    const int rh = std::max(1, static_cast<int>(frame.left.rows * fr));
    const Scalar var = grey_variance(
        frame.left, cv::Rect((frame.left.cols - rw) / 2, (frame.left.rows - rh) / 2, rw, rh));
    if (var.ok()) {
      aperture_target_ = aperture_.step(frame.head.lens.aperture_f_number, var.value);
      if (now != GazeState::kWaiting) {
        // While tracking, small steps only: the climber's first steps (a restart) change the
        // light several-fold, saturating the target for the correlation.
        const double a = frame.head.lens.aperture_f_number, m = setup_.tracker.aperture_tracking_max_step;
        aperture_target_ = std::clamp(aperture_target_, a - m, a + m);
      }
    }
  }
  previous_aperture_ = frame.head.lens.aperture_f_number;
  dynamics::LensCommand lens;
  lens.zoom_mm = setup_.tracker.zoom_mm;
  lens.focus_dioptre = focus_target_;
  lens.aperture_f_number = aperture_target_;
  st.zoom_mm = lens.zoom_mm;
  st.focus_dioptre = lens.focus_dioptre;
  st.aperture_f_number = lens.aperture_f_number;

  out.commands = commands(frame, f, lens);
  if (st.target_visible) {
    out.left_fovea = crop(frame.left, left_error_, setup_.tracker.fovea_crop_px);
    out.right_fovea = crop(frame.right, right_error_, setup_.tracker.fovea_crop_px);
  }
  return out;
}

}  // namespace argus::gaze
