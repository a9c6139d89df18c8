#include "services/uav_navigator/node.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <sstream>

#include "common/app/service_cli.hpp"
#include "common/convert/geometry.hpp"
#include "common/convert/image.hpp"
#include "common/core/format.hpp"
#include "common/core/error.hpp"
#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"

namespace argus::nav {
namespace {

using format::fixed;

const char* phase_name(MissionPhase p) {
  switch (p) {
    case MissionPhase::kTakeOff: return "take-off";
    case MissionPhase::kNavigate: return "navigate";
    case MissionPhase::kApproach: return "approach";
    case MissionPhase::kLand: return "land";
    case MissionPhase::kDone: return "done";
    case MissionPhase::kFailed: return "failed";
  }
  return "unknown";
}

msg::NavPhase to_msg(MissionPhase p) {
  switch (p) {
    case MissionPhase::kTakeOff: return msg::NAV_PHASE_TAKEOFF;
    case MissionPhase::kNavigate: return msg::NAV_PHASE_NAVIGATE;
    case MissionPhase::kApproach: return msg::NAV_PHASE_APPROACH;
    case MissionPhase::kLand: return msg::NAV_PHASE_LAND;
    case MissionPhase::kDone: return msg::NAV_PHASE_DONE;
    case MissionPhase::kFailed: return msg::NAV_PHASE_FAILED;
  }
  return msg::NAV_PHASE_FAILED;
}

msg::Vector3 vec(double x, double y, double z) {
  msg::Vector3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

bool lockstep_of(const config::UavNavigatorConfig& cfg) { return cfg.dds().time_mode() == config::LOCKSTEP; }

std::string image_profile(const config::UavNavigatorConfig& cfg) {
  // The camera writes losslessly in lockstep and as a stream in real time (its qos_profile).
  if (cfg.has_image_qos_profile()) return cfg.image_qos_profile();
  return lockstep_of(cfg) ? qos::kLossless : qos::kImageStream;
}

}  // namespace

Goal goal_of(const config::UavNavigatorConfig& cfg) {
  const auto finite = [](const config::UavNavigatorConfig::Goal& g, const std::string& field) {
    if (!std::isfinite(g.x_m()) || !std::isfinite(g.y_m())) throw usage_error(field + ": x_m and y_m must be finite");
    return Goal{g.x_m(), g.y_m()};
  };
  if (cfg.goal_name().empty()) {
    if (!cfg.has_goal()) {
      throw usage_error("goal: no destination; set goal { x_m: .. y_m: .. } or goal_name (one of `goals`)");
    }
    return finite(cfg.goal(), "goal");
  }
  std::string known;
  for (int i = 0; i < cfg.goals_size(); ++i) {
    if (cfg.goals(i).name() == cfg.goal_name()) return finite(cfg.goals(i), "goals[" + std::to_string(i) + "]");
    known += (known.empty() ? "" : ", ") + cfg.goals(i).name();
  }
  throw usage_error("goal_name: '" + cfg.goal_name() + "' is not among `goals`" +
                    (known.empty() ? std::string(" (there are none)") : " (" + known + ")"));
}

MissionParams mission_params(const config::UavNavigatorConfig& cfg) {
  MissionParams p;
  const auto& m = cfg.mission();
  p.cruise_altitude_m = m.cruise_altitude_m();
  p.approach_radius_m = m.approach_radius_m();
  p.land_radius_m = m.land_radius_m();
  p.approach_speed_mps = m.approach_speed_mps();
  validate(p);
  return p;
}

FlowJunctionParams flow_junction_params(const config::UavNavigatorConfig& cfg) {
  FlowJunctionParams p;
  const auto& f = cfg.flow_junction();
  p.cruise_speed_mps = f.cruise_speed_mps();
  p.junction_threshold = f.junction_threshold();
  p.junction_ratio_limit = f.junction_ratio_limit();
  p.flow_frame_gap = static_cast<int>(f.flow_frame_gap());
  p.hs.alpha = static_cast<float>(f.hs_alpha());
  p.hs.iterations = static_cast<int>(f.hs_iterations());
  p.statistics_median = static_cast<int>(f.statistics_median());
  p.turn_advance_m = f.turn_advance_m();
  p.decision_lookahead_m = f.decision_lookahead_m();
  p.accumulate_yaw = f.accumulate_yaw();
  p.cruise_altitude_m = mission_params(cfg).cruise_altitude_m;
  validate(p);
  return p;
}

ego::EgomotionSensorsParams egomotion_params(const config::UavNavigatorConfig& cfg) {
  ego::EgomotionSensorsParams p;
  // The per-direction speeds keep their proportions (straight on is the fastest).
  const double scale = cfg.egomotion_sensors().cruise_speed_mps() / p.direction_speed_mps[2];
  for (double& v : p.direction_speed_mps) v *= scale;
  return p;
}

// The camera's mount on the body from its world pose and the vehicle state of the same stamp,
// T_body_camera = T_world_body⁻¹ · T_world_camera (camera frame x right, y down, z forward):
// mount_forward_m along body x, pitch_down_rad of the optical axis below body x. The
// egomotion_sensors strategy levels its sensors with it (seed 000 §6.2); false when either
// pose is not finite.
bool mount_of(const msg::CameraInfo& info, const msg::VehicleState& state, ForwardCamera& camera) {
  const Eigen::Isometry3d T_body_camera =
      convert::from_msg(state.T_world_body()).inverse() * convert::from_msg(info.T_world_camera());
  const Eigen::Vector3d axis = T_body_camera.linear().col(2);  // optical axis in the body frame
  if (!T_body_camera.matrix().allFinite() || !(axis.head<2>().norm() > 0.0)) return false;
  camera.mount_forward_m = T_body_camera.translation().x();
  camera.pitch_down_rad = std::atan2(-axis.z(), axis.head<2>().norm());
  return true;
}

bool view_of(const msg::VehicleState& s, VehicleView& out) {
  out.stamp_ns = s.header().stamp_ns();
  const auto& t = s.T_world_body().position_m();
  out.position_m = Eigen::Vector3d(t.x(), t.y(), t.z());
  out.velocity_world_mps =
      Eigen::Vector3d(s.velocity_world_mps().x(), s.velocity_world_mps().y(), s.velocity_world_mps().z());
  out.roll_rad = s.euler_rpy_rad().x();
  out.pitch_rad = s.euler_rpy_rad().y();
  out.yaw_rad = s.euler_rpy_rad().z();
  out.landed = s.landed();
  out.collided = s.collided();
  return out.position_m.allFinite() && out.velocity_world_mps.allFinite() && std::isfinite(out.roll_rad) &&
         std::isfinite(out.pitch_rad) && std::isfinite(out.yaw_rad);
}

void to_msg(const Command& c, msg::NavCommand& out) {
  out.mode(c.mode == CommandMode::kFly ? msg::NAV_FLY : c.mode == CommandMode::kLand ? msg::NAV_LAND : msg::NAV_HOLD);
  out.yaw_ref_rad(c.yaw_ref_rad);
  out.forward_speed_mps(c.forward_speed_mps);
  out.hold_altitude(c.hold_altitude);
  out.altitude_m(c.altitude_m);
  out.vertical_speed_mps(c.vertical_speed_mps);
}

std::string format_summary(const NavSummary& s) {
  std::ostringstream out;
  out << "argus-nav: " << s.frames << " frames answered in " << fixed(s.elapsed_s, 1) << " s, " << s.junctions
      << " junction decisions, " << s.bad_frames << " bad frames, " << s.bad_states << " bad states, " << s.unmatched
      << " frames without their state, " << s.without_camera << " frames before any camera_info; phase at the end: "
      << s.phase << "\n";
  if (!s.outcome.empty()) out << "  " << s.outcome << "\n";
  return out.str();
}

NavNode::NavNode(const config::UavNavigatorConfig& cfg, uint32_t domain, app::ShutdownSignal& shutdown)
    : cfg_(cfg),
      shutdown_(shutdown),
      lockstep_(lockstep_of(cfg)),
      goal_(goal_of(cfg)),
      mission_(mission_params(cfg), goal_),
      participant_(app::participant_options(cfg.dds(), domain, cfg.name())),
      status_(participant_, cfg.name(), cfg.dds().status_period_s()),
      image_reader_(participant_, cfg.image_topic(), image_profile(cfg), dds::ReaderOptions{lockstep_ ? 4096u : 4u}),
      info_reader_(participant_, cfg.camera_info_topic(), image_profile(cfg), dds::ReaderOptions{lockstep_ ? 4096u : 4u}),
      state_reader_(participant_, cfg.state_topic(), lockstep_ ? qos::kLossless : qos::kStateStream,
                    dds::ReaderOptions{4096u}),
      command_writer_(participant_, cfg.command_topic(), lockstep_ ? qos::kLossless : qos::kStateStream),
      diagnostics_writer_(participant_, cfg.diagnostics_topic(), qos::kLossless),
      event_writer_(participant_, cfg.event_topic(), qos::kLossless),
      steps_(participant_, cfg.name(), lockstep_) {
  // The strategies check their parameters now: a bad config fails at start-up.
  if (cfg.strategy() == config::UavNavigatorConfig::FLOW_JUNCTION) {
    (void)flow_junction_params(cfg);
  } else {
    (void)egomotion_params(cfg);
  }
  diag_msg_.strategy(cfg.strategy() == config::UavNavigatorConfig::FLOW_JUNCTION ? "flow_junction"
                                                                                   : "egomotion_sensors");
  diag_msg_.goal_m(vec(goal_.x_m, goal_.y_m, 0));
  ARGUS_INFO("strategy " << diag_msg_.strategy() << ", goal (" << fixed(goal_.x_m, 1) << ", " << fixed(goal_.y_m, 1)
                         << ")" << (cfg.goal_name().empty() ? "" : " '" + cfg.goal_name() + "'") << ", "
                         << (lockstep_ ? "lockstep" : "real time"));
  status_.set_state(msg::SERVICE_READY, "waiting for frames on '" + cfg.image_topic() + "'");
}

uint32_t NavNode::publish(const Command& c, int64_t stamp_ns) {
  to_msg(c, command_msg_);
  command_msg_.header().stamp_ns(stamp_ns);  // the frame's: the clock master matches it to its step
  command_msg_.header().seq(seq_);
  command_msg_.header().frame_id("world");
  uint32_t n = 0;
  if (command_writer_.write(command_msg_)) ++n;
  else ARGUS_WARN("the command for t = " << fixed(time::ns_to_s(stamp_ns), 3) << " s could not be written");
  diag_msg_.header() = command_msg_.header();
  diag_msg_.yaw_ref_rad(c.yaw_ref_rad);
  diag_msg_.forward_speed_mps(c.mode == CommandMode::kFly ? c.forward_speed_mps : 0.0);
  if (diagnostics_writer_.write(diag_msg_)) ++n;
  ++seq_;
  status_.add_out(n);
  return n;
}

uint32_t NavNode::answer_hold(int64_t stamp_ns, const std::string& why) {
  Command hold;
  hold.mode = CommandMode::kHold;
  hold.yaw_ref_rad = have_view_ ? last_view_.yaw_rad : 0.0;
  hold.altitude_m = have_view_ ? last_view_.position_m.z() : 0.0;
  diag_msg_.why(why.substr(0, 255));
  diag_msg_.has_flow_junction(false);
  diag_msg_.has_egomotion(false);
  status_.add_input_error();
  return publish(hold, stamp_ns);
}

void NavNode::fill_strategy_diagnostics() {
  diag_msg_.has_flow_junction(false);
  diag_msg_.has_egomotion(false);
  if (flow_junction_) {
    const FlowJunctionDiagnostics& d = flow_junction_->diagnostics();
    msg::FlowJunctionStatus& f = diag_msg_.flow_junction();
    diag_msg_.has_flow_junction(true);
    f.state(std::string(to_string(d.state)));
    f.flow_computed(d.flow_computed);
    f.flow_paused(d.flow_paused);
    f.mean_flow_px(d.mean_flow_px);
    f.template_centre_px(d.template_centre_px);
    f.min_template_sum(d.min_template_sum);
    f.psi_p1_rad(d.psi_p1_rad);
    f.post_turn(d.post_turn);
    f.expected_centre_px(d.expected_centre_px);
    f.psi_p2_rad(d.psi_p2_rad);
    f.statistics_valid(d.statistics_valid);
    f.v_xl(d.statistics.var_x_left);
    f.v_xr(d.statistics.var_x_right);
    f.v_yl(d.statistics.var_y_left);
    f.v_yr(d.statistics.var_y_right);
    f.v_ml(d.statistics.magnitude_left);
    f.v_mr(d.statistics.magnitude_right);
    f.v_ml_median(d.v_ml_median);
    f.v_mr_median(d.v_mr_median);
    f.ratio(d.ratio);
    f.below_threshold(d.below_threshold);
    f.junction_frame(d.junction_frame);
    f.junction_armed(d.junction_armed);
    f.junction(d.junction);
    f.action(d.junction ? std::string(to_string(d.decision.action)) : std::string());
    f.distance_straight_m(d.decision.distance_m[0]);
    f.distance_left_m(d.decision.distance_m[1]);
    f.distance_right_m(d.decision.distance_m[2]);
    std::ostringstream why;
    if (d.junction) {
      why << "junction (v_mL " << fixed(d.v_ml_median, 3) << ", v_mR " << fixed(d.v_mr_median, 3) << " < T_L, ratio "
          << fixed(d.ratio) << "): " << to_string(d.decision.action) << ", goal distances straight "
          << fixed(d.decision.distance_m[0], 1) << " / left " << fixed(d.decision.distance_m[1], 1) << " / right "
          << fixed(d.decision.distance_m[2], 1) << " m";
    } else if (d.flow_paused) {
      why << "turning, flow paused";
    } else {
      why << to_string(d.state) << ": C_c " << fixed(d.template_centre_px, 1) << " px -> psi_p1 "
          << fixed(d.psi_p1_rad * 180 / M_PI, 1) << " deg";
      if (d.post_turn) why << ", C_e " << fixed(d.expected_centre_px, 1) << " px -> psi_p2 " << fixed(d.psi_p2_rad * 180 / M_PI, 1) << " deg";
    }
    diag_msg_.why(why.str().substr(0, 255));
  }
}

uint32_t NavNode::handle(const msg::Image& image, const msg::VehicleState& state, NavSummary& s) {
  const int64_t stamp = image.header().stamp_ns();
  VehicleView view;
  if (!view_of(state, view)) {
    ++s.bad_states;
    ARGUS_WARN("frame " << image.header().seq() << " at t = " << fixed(time::ns_to_s(stamp), 3)
                        << " s: its vehicle state has NaN/Inf values: answered with hold");
    return answer_hold(stamp, "the vehicle state has NaN/Inf values: holding");
  }
  last_view_ = view;
  have_view_ = true;
  std::string error;
  const cv::Mat frame = convert::view(image, &error);
  if (frame.empty()) {
    ++s.bad_frames;
    ARGUS_WARN("frame " << image.header().seq() << ": " << error);
    return answer_hold(stamp, "bad frame: " + error);
  }
  // The strategies read pixels with the camera model of camera_info (focal length, centre,
  // the sensors' directions): a frame of another size would be read with the wrong one.
  if (camera_ && (frame.cols != camera_->width_px || frame.rows != camera_->height_px)) {
    ++s.bad_frames;
    const std::string why = "the frame is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                            " px but camera_info on '" + cfg_.camera_info_topic() + "' says " +
                            std::to_string(camera_->width_px) + "x" + std::to_string(camera_->height_px);
    ARGUS_WARN("frame " << image.header().seq() << ": " << why << ": answered with hold");
    return answer_hold(stamp, why);
  }
  diag_msg_.position_m(vec(view.position_m.x(), view.position_m.y(), view.position_m.z()));
  diag_msg_.yaw_rad(view.yaw_rad);
  diag_msg_.distance_to_goal_m(horizontal_distance_m(view.position_m, goal_));
  const MissionPhase before = mission_.phase();
  const MissionPhase phase = mission_.update(view);
  if (const auto& t = mission_.last_transition(); t && phase != before) {
    const std::string text = std::string(phase_name(t->from)) + " -> " + phase_name(t->to) + ": " +
                             std::string(to_string(t->reason)) + " at (" + fixed(t->position_m.x(), 1) + ", " +
                             fixed(t->position_m.y(), 1) + ", " + fixed(t->position_m.z(), 1) + ") m, " +
                             fixed(t->distance_to_goal_m, 1) + " m from the goal";
    diag_msg_.last_transition(text.substr(0, 127));
    ARGUS_INFO(text);
  }
  diag_msg_.phase(to_msg(phase));
  Command strategy_command;
  diag_msg_.has_flow_junction(false);
  diag_msg_.has_egomotion(false);
  diag_msg_.why(std::string(phase_name(phase)));
  if (phase == MissionPhase::kNavigate) {
    try {
      if (cfg_.strategy() == config::UavNavigatorConfig::FLOW_JUNCTION) {
        if (!flow_junction_) {
          FlowJunctionParams p = flow_junction_params(cfg_);
          // The full frame's focal length, for removing the flow of the vehicle's own rotation.
          if (cfg_.flow_junction().derotate() && camera_) p.derotate_fx_px = camera_->fx;
          flow_junction_ = std::make_unique<FlowJunction>(p);
        }
        const auto out = flow_junction_->step(frame, view, goal_);
        strategy_command = out.command;
        if (out.diagnostics.junction) ++s.junctions;
        fill_strategy_diagnostics();
      } else {
        if (!egomotion_) egomotion_ = std::make_unique<ego::EgomotionSensors>(egomotion_params(cfg_));
        cv::Mat grey;
        if (frame.channels() == 3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
        else grey = frame;
        const ego::StepResult r = egomotion_->step(grey, view, camera_.value_or(ForwardCamera{}), goal_);
        strategy_command = r.command;
        const ego::Diagnostics& d = r.diagnostics;
        msg::EgomotionStatus& e = diag_msg_.egomotion();
        diag_msg_.has_egomotion(true);
        e.points_tracked(static_cast<uint32_t>(d.tracked_points));
        e.points_static(static_cast<uint32_t>(d.static_points));
        e.points_dynamic(static_cast<uint32_t>(d.dynamic_points));
        e.points_outliers(static_cast<uint32_t>(d.outlier_points));
        e.egomotion_valid(d.egomotion_valid);
        e.omega_rps(vec(d.omega_rad_s.x(), d.omega_rad_s.y(), d.omega_rad_s.z()));
        e.translation_direction(vec(d.t_direction.x(), d.t_direction.y(), d.t_direction.z()));
        e.sensors_valid(d.sensors_valid);
        const auto sensor = [](const ego::SensorReading& reading) {
          msg::DistanceSensor m;
          m.distance_m(reading.distance_m);
          m.distance_class(std::string(ego::to_string(reading.distance_class)));
          m.points(static_cast<uint32_t>(reading.points));
          m.dynamic_points(static_cast<uint32_t>(reading.dynamic_points));
          return m;
        };
        for (size_t i = 0; i < 5; ++i) {
          e.sensors()[i] = sensor(d.sensors[i]);
          e.vote_score()[i] = d.vote.score[i];
          e.vote_allowed()[i] = d.vote.allowed[i];
        }
        e.down(sensor(d.down));
        e.direction(d.direction_chosen ? std::string(ego::to_string(d.direction)) : std::string());
        e.vote_why(d.vote_why.substr(0, 255));
        e.height_action(std::string(ego::to_string(d.height_action)));
        diag_msg_.why(d.why.substr(0, 255));
      }
    } catch (const Error& e) {
      ++s.bad_frames;
      ARGUS_WARN("frame " << image.header().seq() << ": " << e.what());
      return answer_hold(stamp, std::string("the strategy refused the frame: ") + e.what());
    }
  }
  const Command cmd = mission_.command(view, strategy_command);
  const uint32_t n = publish(cmd, stamp);
  ++s.frames;
  if (phase == MissionPhase::kDone && !goal_announced_) {
    goal_announced_ = true;
    const double error_m = horizontal_distance_m(view.position_m, goal_);
    msg::MissionEvent e;
    e.header().stamp_ns(stamp);
    e.header().frame_id("world");
    e.kind(msg::MISSION_GOAL_REACHED);
    e.position_m(vec(view.position_m.x(), view.position_m.y(), view.position_m.z()));
    s.outcome = "goal reached: landed at (" + fixed(view.position_m.x()) + ", " + fixed(view.position_m.y()) + ") m, " +
                fixed(error_m) + " m from the goal (" + fixed(goal_.x_m, 1) + ", " + fixed(goal_.y_m, 1) + ")";
    e.text(s.outcome.substr(0, 255));
    if (!event_writer_.write(e)) ARGUS_ERROR("the goal event could not be published");
    ARGUS_INFO(s.outcome);
  } else if (phase == MissionPhase::kFailed && s.outcome.empty()) {
    s.outcome = "mission failed: the vehicle collided at (" + fixed(view.position_m.x()) + ", " +
                fixed(view.position_m.y()) + ", " + fixed(view.position_m.z()) + ") m";
    ARGUS_WARN(s.outcome);
  }
  return n;
}

NavSummary NavNode::run() {
  NavSummary s;
  const auto start = std::chrono::steady_clock::now();
  msg::VehicleState state;
  msg::CameraInfo info;
  msg::Image image;
  bool running = false;
  // A camera_info: the camera model of the frames (and, once, the mount; see below).
  const auto on_info = [&](const msg::CameraInfo& m) {
    if (m.fx_px() > 0 && std::isfinite(m.fx_px()) && std::isfinite(m.fy_px())) {
      ForwardCamera c;
      c.width_px = static_cast<int>(m.width_px());
      c.height_px = static_cast<int>(m.height_px());
      c.fx = m.fx_px();
      c.fy = m.fy_px();
      c.cx = m.cx_px();
      c.cy = m.cy_px();
      if (camera_) {
        c.mount_forward_m = camera_->mount_forward_m;
        c.pitch_down_rad = camera_->pitch_down_rad;
      }
      camera_ = c;
      if (!mount_known_) mount_info_ = m;
    } else {
      status_.add_input_error();
      ARGUS_WARN("camera_info at t = " << fixed(time::ns_to_s(m.header().stamp_ns()), 3) << " s has fx " << m.fx_px()
                                       << ", fy " << m.fy_px() << " px: ignored");
    }
  };
  while (!shutdown_.requested()) {
    while (state_reader_.take(state)) {
      states_[state.header().stamp_ns()] = state;
      status_.add_in();
    }
    while (states_.size() > 512) states_.erase(states_.begin());
    while (info_reader_.take(info)) on_info(info);
    // The mount once, from the first camera_info whose state is here (same stamp).
    if (!mount_known_ && mount_info_ && camera_) {
      const auto st = states_.find(mount_info_->header().stamp_ns());
      if (st != states_.end() && mount_of(*mount_info_, st->second, *camera_)) {
        mount_known_ = true;
        ARGUS_INFO("camera mount from camera_info: " << fixed(camera_->mount_forward_m, 2) << " m forward, pitched "
                                                     << fixed(camera_->pitch_down_rad * 57.29577951308232, 1)
                                                     << " deg down");
      }
    }
    // Wait on what the oldest frame lacks: a new frame, or the state of the frame waiting
    // (the two topics arrive in either order).
    const bool waiting_for_state =
        !pending_.empty() && states_.find(pending_.front().header().stamp_ns()) == states_.end();
    if (waiting_for_state) {
      if (state_reader_.take(state, nullptr, std::chrono::milliseconds(20))) {
        states_[state.header().stamp_ns()] = state;
        status_.add_in();
      }
    } else if (!pending_.empty() && !camera_) {
      if (info_reader_.take(info, nullptr, std::chrono::milliseconds(20))) on_info(info);
    }
    while (image_reader_.take(image, nullptr, std::chrono::milliseconds(pending_.empty() ? 20 : 0))) {
      status_.add_in();
      pending_.push_back(image);
      if (!running) {
        status_.set_state(msg::SERVICE_RUNNING, "navigating");
        running = true;
      }
    }
    // Oldest first; a frame waits for its state (and the first one for the camera's info).
    while (!pending_.empty()) {
      const msg::Image& front = pending_.front();
      const int64_t stamp = front.header().stamp_ns();
      const auto it = states_.find(stamp);
      uint32_t outputs = 0;
      if (it != states_.end() && !camera_) {
        // Its state is here but no camera model yet: the camera sends camera_info with every
        // frame, so it is a moment late, or it never comes (a wrong topic). Not for ever: a
        // lockstep master waits for this frame's answer.
        const auto now = std::chrono::steady_clock::now();
        if (!waiting_for_camera_since_) waiting_for_camera_since_ = now;
        const bool backlog = pending_.size() > cfg_.max_pending_frames();  // real time: do not fall behind
        if (!backlog && now - *waiting_for_camera_since_ < std::chrono::duration<double>(cfg_.camera_info_timeout_s())) {
          break;
        }
        ++s.without_camera;
        ARGUS_WARN("frame " << front.header().seq() << " at t = " << fixed(time::ns_to_s(stamp), 3)
                            << " s: no camera_info on '" << cfg_.camera_info_topic() << "' after "
                            << fixed(std::chrono::duration<double>(now - *waiting_for_camera_since_).count(), 1)
                            << " s: answered with hold");
        outputs = answer_hold(stamp, "no camera_info on '" + cfg_.camera_info_topic() + "' yet");
        states_.erase(states_.begin(), std::next(it));
      } else if (it != states_.end()) {
        outputs = handle(front, it->second, s);
        states_.erase(states_.begin(), std::next(it));  // frames come in stamp order
      } else if (pending_.size() > cfg_.max_pending_frames()) {
        ++s.unmatched;
        ARGUS_WARN("no vehicle state stamped " << stamp << " ns arrived for frame " << front.header().seq()
                                               << ": answered with hold");
        outputs = answer_hold(stamp, "no vehicle state of this frame's stamp");
      } else {
        break;
      }
      steps_.done(stamp, outputs);
      pending_.pop_front();
      waiting_for_camera_since_.reset();  // the next frame waits afresh
    }
  }
  s.phase = phase_name(mission_.phase());
  if (s.outcome.empty()) {
    s.outcome = have_view_ ? "stopped in phase " + s.phase + " at (" + fixed(last_view_.position_m.x()) + ", " +
                                 fixed(last_view_.position_m.y()) + ", " + fixed(last_view_.position_m.z()) + ") m, " +
                                 fixed(horizontal_distance_m(last_view_.position_m, goal_)) + " m from the goal"
                           : "stopped before any frame";
  }
  s.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  status_.set_state(msg::SERVICE_STOPPING, s.phase);
  (void)command_writer_.wait_for_acknowledgments(std::chrono::milliseconds(1000));
  (void)diagnostics_writer_.wait_for_acknowledgments(std::chrono::milliseconds(1000));
  return s;
}

}  // namespace argus::nav
