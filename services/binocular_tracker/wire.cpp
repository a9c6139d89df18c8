#include "services/binocular_tracker/wire.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "common/convert/geometry.hpp"

namespace argus::gaze {

namespace {

msg::Point2 point(const Eigen::Vector2d& v) { return convert::to_msg(v); }
msg::Vector3 vector3(const Eigen::Vector3d& v) { return convert::to_msg(v); }

}  // namespace

msg::GazeStateKind to_msg(GazeState s) {
  switch (s) {
    case GazeState::kWaiting: return msg::GAZE_WAITING;
    case GazeState::kSaccade: return msg::GAZE_SACCADE;
    case GazeState::kMicroSaccade: return msg::GAZE_MICRO_SACCADE;
    case GazeState::kFixation: return msg::GAZE_FIXATION;
    case GazeState::kPursuit: return msg::GAZE_PURSUIT;
    case GazeState::kVergence: return msg::GAZE_VERGENCE;
  }
  return msg::GAZE_WAITING;
}

std::string_view name_of(msg::GazeStateKind s) {
  switch (s) {
    case msg::GAZE_WAITING: return to_string(GazeState::kWaiting);
    case msg::GAZE_SACCADE: return to_string(GazeState::kSaccade);
    case msg::GAZE_MICRO_SACCADE: return to_string(GazeState::kMicroSaccade);
    case msg::GAZE_FIXATION: return to_string(GazeState::kFixation);
    case msg::GAZE_PURSUIT: return to_string(GazeState::kPursuit);
    case msg::GAZE_VERGENCE: return to_string(GazeState::kVergence);
  }
  return "unknown";
}

dynamics::HeadState from_msg(const msg::HeadState& m) {
  dynamics::HeadState s;
  const double pos[dynamics::kHeadJointCount] = {m.pan_rad(), m.tilt_rad(), m.vergence_left_rad(),
                                                 m.vergence_right_rad()};
  const double vel[dynamics::kHeadJointCount] = {m.pan_rate_rps(), m.tilt_rate_rps(), m.vergence_left_rate_rps(),
                                                 m.vergence_right_rate_rps()};
  for (int i = 0; i < dynamics::kHeadJointCount; ++i) {
    s.joints[static_cast<size_t>(i)] = {pos[i], vel[i], m.at_limit()};
  }
  s.lens.zoom_mm = m.zoom_mm();
  // focus_m = focus_distance_m(dioptre): +inf at 0 dpt. A NaN stays NaN (the core refuses it).
  s.lens.focus_dioptre = dynamics::focus_dioptre_of_distance(m.focus_m());
  s.lens.aperture_f_number = m.aperture_f();
  return s;
}

void to_msg(const TimedHeadCommand& c, msg::HeadCommand& out) {
  out.header().stamp_ns(c.stamp_ns);
  const auto& j = c.command.joints;
  out.mode(j[0].mode == dynamics::JointMode::kPosition ? msg::JOINT_POSITION : msg::JOINT_VELOCITY);
  out.pan(j[0].value);
  out.tilt(j[1].value);
  out.vergence_left(j[2].value);
  out.vergence_right(j[3].value);
  out.zoom_mm(c.command.lens.zoom_mm);
  const double d = c.command.lens.focus_dioptre;
  out.focus_m(d > 0.0 ? 1.0 / d : std::numeric_limits<double>::infinity());
  out.aperture_f(c.command.lens.aperture_f_number);
}

void to_msg(const GazeOutput& out, const GazeTrackerCounters& counters, uint64_t commands_sent,
            msg::GazeStatus& m) {
  const GazeStatus& s = out.status;
  m.state(to_msg(s.state));
  m.track_id(s.track_id);
  m.frame_ok(s.frame_ok);
  m.target_visible(s.target_visible);
  m.left_error_px(point(s.left_error_px));
  m.right_error_px(point(s.right_error_px));
  m.left_score(s.left_score);
  m.right_score(s.right_score);
  m.flow_valid(s.flow_valid);
  m.left_flow_px_s(point(s.left_flow_px_s));
  m.right_flow_px_s(point(s.right_flow_px_s));
  m.left_filtered_px_s(point(s.left_filtered_px_s));
  m.right_filtered_px_s(point(s.right_filtered_px_s));
  m.position_valid(s.position_valid);
  m.target_base_m(vector3(s.target_base_m));
  m.target_world_m(vector3(s.target_world_m));
  m.depth_m(s.depth_m);
  m.ttc_valid(s.ttc_valid);
  m.time_to_contact_s(s.time_to_contact_s);
  m.flow_disparity_x_px_s(s.flow_disparity_x_px_s);
  m.alpha_rad(s.alpha_rad);
  m.focus_dioptre(s.focus_dioptre);
  m.zoom_mm(s.zoom_mm);
  m.aperture_f_number(s.aperture_f_number);
  m.cross_checked(s.cross_checked);
  m.cross_check_distance_m(s.cross_check_distance_m);
  m.cross_check_flagged(s.cross_check_flagged);
  m.transitioned(out.transition.has_value());
  if (out.transition) {
    m.previous_state(to_msg(out.transition->from));
    m.cause(std::string(to_string(out.transition->cause)).substr(0, 64));
    m.detail(out.transition->detail.substr(0, 255));
  } else {
    m.previous_state(to_msg(s.state));
    m.cause("");
    m.detail("");
  }
  m.frames(counters.frames);
  m.bad_frames(counters.bad_frames);
  m.commands(commands_sent);
}

}  // namespace argus::gaze
