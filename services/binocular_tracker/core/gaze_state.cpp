#include "services/binocular_tracker/core/gaze_state.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <optional>
#include <utility>

#include <Eigen/Geometry>

#include "common/core/error.hpp"
#include "common/core/time.hpp"

namespace argus::gaze {

namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw usage_error(std::string("GazeStateParams.") + field + ": " + rule);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

template <typename... Args>
std::string text(const Args&... args) {
  std::ostringstream os;
  os.precision(4);
  (os << ... << args);
  return os.str();
}

}  // namespace

std::string_view to_string(GazeState state) {
  switch (state) {
    case GazeState::kWaiting: return "waiting";
    case GazeState::kSaccade: return "saccade";
    case GazeState::kMicroSaccade: return "micro-saccade";
    case GazeState::kFixation: return "fixation";
    case GazeState::kPursuit: return "pursuit";
    case GazeState::kVergence: return "vergence";
  }
  return "unknown";
}

std::string_view to_string(TransitionCause cause) {
  switch (cause) {
    case TransitionCause::kTargetCued: return "target cued by the surveillance tracker";
    case TransitionCause::kSaccadeComplete: return "saccade complete";
    case TransitionCause::kSaccadeTimeout: return "saccade timed out";
    case TransitionCause::kFixated: return "target fixated in both eyes";
    case TransitionCause::kFixationTimeout: return "fixation timed out";
    case TransitionCause::kLeftHoropter: return "target left the horopter";
    case TransitionCause::kOnHoropter: return "target back on the horopter";
    case TransitionCause::kMicroSaccade: return "view angle beyond alpha_min: micro-saccade";
    case TransitionCause::kTargetLost: return "target lost";
    case TransitionCause::kCrossCheckFailed: return "cross-check with the surveillance tracker failed";
  }
  return "unknown";
}

void validate(const GazeStateParams& p) {
  require(positive(p.alpha_min_rad), "alpha_min_rad", "must be finite and > 0");
  require(positive(p.fixation_tolerance_px), "fixation_tolerance_px", "must be finite and > 0");
  require(positive(p.vergence_exit_disparity_px) &&
              p.vergence_exit_disparity_px < p.vergence_enter_disparity_px &&
              std::isfinite(p.vergence_enter_disparity_px),
          "vergence_exit_disparity_px", "must be > 0 and < vergence_enter_disparity_px");
  require(positive(p.vergence_exit_flow_px_s) &&
              p.vergence_exit_flow_px_s < p.vergence_enter_flow_px_s &&
              std::isfinite(p.vergence_enter_flow_px_s),
          "vergence_exit_flow_px_s", "must be > 0 and < vergence_enter_flow_px_s");
  require(positive(p.lost_timeout_s), "lost_timeout_s", "must be finite and > 0");
  require(positive(p.saccade_timeout_s), "saccade_timeout_s", "must be finite and > 0");
  require(positive(p.fixation_timeout_s), "fixation_timeout_s", "must be finite and > 0");
}

Scalar view_angle_rad(const Eigen::Vector3d& cyclopean_world, const Eigen::Vector3d& fixation_world,
                      const Eigen::Vector3d& target_world) {
  if (!cyclopean_world.allFinite() || !fixation_world.allFinite() || !target_world.allFinite()) {
    return {Status::kNonFinite, 0.0};
  }
  const Eigen::Vector3d a = fixation_world - cyclopean_world;
  const Eigen::Vector3d b = target_world - cyclopean_world;
  if (!(a.norm() > 1e-9) || !(b.norm() > 1e-9)) return {Status::kDegenerate, 0.0};
  // atan2(|a × b|, a · b): accurate for small angles, unlike acos.
  return {Status::kOk, std::atan2(a.cross(b).norm(), a.dot(b))};
}

Scalar view_angle_from_image_rad(const Eigen::Vector2d& left_error_px,
                                 const Eigen::Vector2d& right_error_px, double focal_px) {
  if (!left_error_px.allFinite() || !right_error_px.allFinite() || !std::isfinite(focal_px)) {
    return {Status::kNonFinite, 0.0};
  }
  if (!(focal_px > 0.0)) return {Status::kDegenerate, 0.0};
  const double e = std::max(left_error_px.norm(), right_error_px.norm());
  return {Status::kOk, std::atan(e / focal_px)};
}

GazeStateMachine::GazeStateMachine(const GazeStateParams& params) : params_(params) {
  validate(params);
}

double GazeStateMachine::time_in_state_s() const { return time::ns_to_s(now_ns_ - entered_ns_); }

bool GazeStateMachine::visual_state() const {
  return state_ == GazeState::kFixation || state_ == GazeState::kPursuit ||
         state_ == GazeState::kVergence;
}

GazeStep GazeStateMachine::go(GazeState to, TransitionCause cause, int64_t stamp_ns,
                              std::string detail) {
  GazeTransition t{.from = state_, .to = to, .cause = cause, .stamp_ns = stamp_ns,
                   .detail = std::move(detail)};
  state_ = to;
  entered_ns_ = now_ns_;
  last_seen_ns_ = now_ns_;  // the lost timer starts afresh in the new state
  ++transitions_;
  return {.state = state_, .transition = std::move(t)};
}

GazeStep GazeStateMachine::step(const GazeInputs& in) {
  if (!started_) {
    started_ = true;
    now_ns_ = entered_ns_ = last_seen_ns_ = in.stamp_ns;
  } else if (in.stamp_ns <= now_ns_) {
    if (in.stamp_ns < now_ns_) ++non_increasing_;
  } else {
    now_ns_ = in.stamp_ns;
  }
  const bool visible = in.target_visible && std::isfinite(in.alpha_rad) &&
                       in.left_error_px.allFinite() && in.right_error_px.allFinite();
  if (visible) last_seen_ns_ = now_ns_;
  const int64_t t = in.stamp_ns;
  const double in_state_s = time_in_state_s();

  switch (state_) {
    case GazeState::kWaiting:
      if (in.target_cued) return go(GazeState::kSaccade, TransitionCause::kTargetCued, t, "");
      return {state_, std::nullopt};
    case GazeState::kSaccade:
    case GazeState::kMicroSaccade:
      if (in.saccade_complete) {
        return go(GazeState::kFixation, TransitionCause::kSaccadeComplete, t,
                  text("after ", in_state_s, " s"));
      }
      if (in_state_s > params_.saccade_timeout_s) {
        return go(GazeState::kWaiting, TransitionCause::kSaccadeTimeout, t,
                  text(in_state_s, " s > ", params_.saccade_timeout_s, " s"));
      }
      return {state_, std::nullopt};
    case GazeState::kFixation:
    case GazeState::kPursuit:
    case GazeState::kVergence:
      break;
  }

  // The visual states.
  if (in.cross_check_failed && params_.reacquire_on_cross_check) {
    return go(GazeState::kSaccade, TransitionCause::kCrossCheckFailed, t, "re-acquire");
  }
  const double unseen_s = time::ns_to_s(now_ns_ - last_seen_ns_);
  if (unseen_s > params_.lost_timeout_s) {
    return go(GazeState::kWaiting, TransitionCause::kTargetLost, t,
              text("not seen for ", unseen_s, " s > ", params_.lost_timeout_s, " s"));
  }
  if (!visible) return {state_, std::nullopt};
  // seed 001 §2.4: "If α − α_min > 0 then a µsaccade motion planning is activated."
  if (in.alpha_rad - params_.alpha_min_rad > 0.0) {
    return go(GazeState::kMicroSaccade, TransitionCause::kMicroSaccade, t,
              text("alpha ", in.alpha_rad, " rad > alpha_min ", params_.alpha_min_rad, " rad"));
  }
  const double disparity_px = std::fabs(in.left_error_px.x() - in.right_error_px.x());
  const double flow_px_s =
      std::isfinite(in.flow_disparity_x_px_s) ? std::fabs(in.flow_disparity_x_px_s) : 0.0;
  switch (state_) {
    case GazeState::kFixation: {
      const double worst = std::max(in.left_error_px.norm(), in.right_error_px.norm());
      if (worst <= params_.fixation_tolerance_px) {
        return go(GazeState::kPursuit, TransitionCause::kFixated, t,
                  text("fixation error ", worst, " px <= ", params_.fixation_tolerance_px, " px"));
      }
      if (in_state_s > params_.fixation_timeout_s) {
        return go(GazeState::kWaiting, TransitionCause::kFixationTimeout, t,
                  text("fixation error ", worst, " px after ", in_state_s, " s"));
      }
      break;
    }
    case GazeState::kPursuit:
      if (disparity_px > params_.vergence_enter_disparity_px ||
          flow_px_s > params_.vergence_enter_flow_px_s) {
        return go(GazeState::kVergence, TransitionCause::kLeftHoropter, t,
                  text("disparity ", disparity_px, " px, flow disparity ", flow_px_s, " px/s"));
      }
      break;
    case GazeState::kVergence:
      if (disparity_px < params_.vergence_exit_disparity_px &&
          flow_px_s < params_.vergence_exit_flow_px_s) {
        return go(GazeState::kPursuit, TransitionCause::kOnHoropter, t,
                  text("disparity ", disparity_px, " px, flow disparity ", flow_px_s, " px/s"));
      }
      break;
    default:
      break;
  }
  return {state_, std::nullopt};
}

}  // namespace argus::gaze
