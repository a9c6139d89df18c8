#include "services/uav_navigator/offline/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "common/core/error.hpp"
#include "common/core/geometry.hpp"
#include "common/world/renderer.hpp"
#include "common/world/world.hpp"
#include "services/camera_source/core/world_view.hpp"
#include "services/vehicle_dynamics/core/simulator.hpp"
#include "services/vehicle_dynamics/world_collision.hpp"

namespace argus::nav {

std::string_view to_string(MissionResult r) {
  switch (r) {
    case MissionResult::kReached: return "reached";
    case MissionResult::kCollided: return "collided";
    case MissionResult::kTimeout: return "timeout";
  }
  return "unknown";
}

std::string_view to_string(StrategyKind k) {
  switch (k) {
    case StrategyKind::kFlowJunction: return "flow_junction";
    case StrategyKind::kEgomotionSensors: return "egomotion_sensors";
  }
  return "unknown";
}

namespace {

/// Distance [m] from p to an axis-aligned box (0 inside).
double box_distance_m(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
}

/// Ground-truth clearance of the vehicle centre at t_s: to every box, and to the movers.
struct Clearance {
  double any_m = std::numeric_limits<double>::infinity();
  double mover_m = std::numeric_limits<double>::infinity();
};
Clearance clearance_of(const world::World& w, const Eigen::Vector3d& p, double t_s,
                       std::vector<world::MoverState>& movers) {
  Clearance c;
  for (const auto& b : w.scene().boxes) c.any_m = std::min(c.any_m, box_distance_m(p, b.min_m, b.max_m));
  if (w.movers_at(t_s, movers) == world::Status::kOk) {
    for (const auto& m : movers) {
      const world::Box b = m.box();
      c.mover_m = std::min(c.mover_m, box_distance_m(p, b.min_m, b.max_m));
    }
  }
  c.any_m = std::min(c.any_m, c.mover_m);
  return c;
}

/// The forward camera as the egomotion_sensors strategy sees it (the node gets it from
/// camera_info and the mounting config).
ForwardCamera forward_camera(const ClosedLoopParams& p) {
  const world::PinholeCamera pc = world::pinhole_from_hfov(p.width_px, p.height_px, p.hfov_rad);
  ForwardCamera c;
  c.width_px = p.width_px;
  c.height_px = p.height_px;
  c.fx = pc.fx_px;
  c.fy = pc.fy_px;
  c.cx = pc.cx_px;
  c.cy = pc.cy_px;
  c.mount_forward_m = p.camera_forward_m;
  c.pitch_down_rad = p.camera_pitch_down_rad;
  return c;
}

EgoDecision ego_decision(const VehicleView& v, const ego::Diagnostics& d) {
  EgoDecision e;
  e.stamp_ns = v.stamp_ns;
  e.position_m = v.position_m;
  e.yaw_rad = v.yaw_rad;
  e.reason = d.reason;
  e.direction_chosen = d.direction_chosen;
  e.direction = d.direction;
  for (int i = 0; i < ego::kSensorCount; ++i) {
    e.classes[static_cast<size_t>(i)] = d.sensors[static_cast<size_t>(i)].distance_class;
  }
  e.ground = d.down.distance_class;
  e.height_action = d.height_action;
  e.dynamic_points = d.dynamic_points;
  return e;
}

// As services/vehicle_dynamics/node.cpp simulator_params(): 1 kHz physics, initial pose.
dynamics::SimulatorParams simulator_params(const ClosedLoopParams& p) {
  dynamics::SimulatorParams s;
  s.dt_ns = static_cast<int64_t>(std::llround(1e9 / p.physics_rate_hz));
  dynamics::QuadrotorSimParams q;
  q.initial_state.position_m = p.start_position_m;
  q.initial_state.rpy_rad.z() = p.start_yaw_rad;
  s.quadrotor = q;
  return s;
}

// As services/vehicle_dynamics/node.cpp from_msg(): a nav command for the simulator.
dynamics::NavCommand to_dynamics(const Command& in) {
  dynamics::NavCommand out;
  out.yaw_ref_rad = in.yaw_ref_rad;
  out.forward_speed_mps = in.forward_speed_mps;
  out.vertical_mode = in.hold_altitude ? dynamics::VerticalMode::kAltitude : dynamics::VerticalMode::kVerticalSpeed;
  out.altitude_m = in.altitude_m;
  out.vertical_speed_mps = in.vertical_speed_mps;
  switch (in.mode) {
    case CommandMode::kHold:
      out.forward_speed_mps = 0;
      out.vertical_mode = dynamics::VerticalMode::kVerticalSpeed;
      out.vertical_speed_mps = 0;
      break;
    case CommandMode::kFly: break;
    case CommandMode::kLand: out.land = true; break;
  }
  return out;
}

VehicleView view_of(const dynamics::QuadrotorSim& q, int64_t stamp_ns) {
  const auto& s = q.state();
  VehicleView v;
  v.stamp_ns = stamp_ns;
  v.position_m = s.position_m;
  v.velocity_world_mps = s.velocity_mps;
  v.roll_rad = s.rpy_rad.x();
  v.pitch_rad = s.rpy_rad.y();
  v.yaw_rad = s.rpy_rad.z();
  v.landed = q.phase() == dynamics::FlightPhase::kLanded;
  v.collided = q.phase() == dynamics::FlightPhase::kCrashed;
  return v;
}

Eigen::Isometry3d body_pose(const VehicleView& v) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = v.position_m;
  T.linear() = geometry::quaternion_from_rpy(v.roll_rad, v.pitch_rad, v.yaw_rad).toRotationMatrix();
  return T;
}

std::string event_text(const dynamics::VehicleEvent& e) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << dynamics::to_string(e.kind) << " at " << static_cast<double>(e.stamp_ns) * 1e-9 << " s";
  if (!e.object.empty()) out << ": " << e.object;
  out << " at (" << e.position_m.x() << ", " << e.position_m.y() << ", " << e.position_m.z() << ") m";
  return out.str();
}

}  // namespace

MissionSummary run_closed_loop(const ClosedLoopParams& p, const FrameObserver& observer) {
  const double ratio = p.physics_rate_hz / p.frame_rate_hz;
  if (!(p.frame_rate_hz > 0) || !(p.physics_rate_hz > 0) || std::fabs(ratio - std::round(ratio)) > 1e-9 ||
      ratio < 1) {
    throw usage_error("closed loop: physics_rate_hz / frame_rate_hz must be a whole number >= 1");
  }
  if (p.path_every_frames < 1) throw usage_error("closed loop: path_every_frames must be >= 1");
  const auto steps_per_frame = static_cast<int>(std::lround(ratio));

  // The camera exactly as camera_source builds it for synthetic:city_forward.
  camera::WorldViewParams wv;
  wv.world = p.world;
  wv.width_px = p.width_px;
  wv.height_px = p.height_px;
  wv.hfov_rad = p.hfov_rad;
  FlowJunctionParams strategy_params = p.strategy;
  if (p.derotate_with_camera && strategy_params.derotate_fx_px == 0.0) {
    // The node knows the focal length from camera_info; here from the rendered camera.
    strategy_params.derotate_fx_px = world::pinhole_from_hfov(p.width_px, p.height_px, p.hfov_rad).fx_px;
  }
  wv.T_ref_camera = world::camera_pose(Eigen::Vector3d(p.camera_forward_m, 0, 0), 0.0, p.camera_pitch_down_rad, 0.0);
  camera::WorldView view(wv);
  // The collision world exactly as vehicle_dynamics builds it.
  dynamics::Simulator sim(simulator_params(p), dynamics::collision_world_of(view.world()));
  Mission mission(p.mission, p.goal);
  const bool use_ego = p.strategy_kind == StrategyKind::kEgomotionSensors;
  std::optional<FlowJunction> strategy;
  std::optional<ego::EgomotionSensors> ego_strategy;
  if (use_ego) {
    ego_strategy.emplace(p.ego_strategy);
  } else {
    strategy.emplace(strategy_params);
  }
  const ForwardCamera ego_camera = forward_camera(p);
  cv::Mat grey;
  std::vector<world::MoverState> movers;

  // Until the navigator speaks: climb to and hover at the take-off altitude (as the node).
  dynamics::NavCommand hover;
  hover.yaw_ref_rad = p.start_yaw_rad;
  hover.vertical_mode = dynamics::VerticalMode::kAltitude;
  hover.altitude_m = p.takeoff_altitude_m;
  (void)sim.set_nav_command(hover);

  MissionSummary s;
  s.goal = p.goal;
  const auto max_frames = static_cast<int64_t>(std::ceil(p.timeout_s * p.frame_rate_hz));
  cv::Mat image;
  std::string error;
  size_t events_seen = 0;
  Eigen::Vector3d last_pos = sim.quadrotor()->state().position_m;
  for (int64_t frame = 0;; ++frame) {
    const VehicleView v = view_of(*sim.quadrotor(), sim.stamp_ns());
    s.path_length_m += (v.position_m - last_pos).head<2>().norm();
    last_pos = v.position_m;
    for (; events_seen < sim.events().size(); ++events_seen) {
      const auto& e = sim.events()[events_seen];
      s.events.push_back(event_text(e));
      if (e.kind == dynamics::EventKind::kLanded) {
        s.landing_error_m = horizontal_distance_m(e.position_m, p.goal);
      }
    }
    const MissionPhase phase = mission.update(v);
    if (mission.last_transition()) s.transitions.push_back(*mission.last_transition());
    const bool over = mission.finished() || frame >= max_frames;
    if (over || frame % p.path_every_frames == 0) s.path.push_back({static_cast<double>(v.stamp_ns) * 1e-9, v.position_m, v.yaw_rad, phase});
    if (over) {
      s.frames = static_cast<int>(frame);
      s.time_s = static_cast<double>(v.stamp_ns) * 1e-9;
      s.final_position_m = v.position_m;
      s.result = mission.phase() == MissionPhase::kDone     ? MissionResult::kReached
                 : mission.phase() == MissionPhase::kFailed ? MissionResult::kCollided
                                                            : MissionResult::kTimeout;
      break;
    }
    using Clock = std::chrono::steady_clock;
    const auto seconds_since = [](Clock::time_point t0) {
      return std::chrono::duration<double>(Clock::now() - t0).count();
    };
    auto t0 = Clock::now();
    if (!view.render(body_pose(v), static_cast<double>(v.stamp_ns) * 1e-9, image, &error)) {
      throw Error(ExitCode::kUsage, "closed loop: " + error);
    }
    s.wall.render_s += seconds_since(t0);
    t0 = Clock::now();
    Command strategy_cmd;
    const FlowJunctionDiagnostics* diag = nullptr;
    std::optional<ego::StepResult> ego_out;
    if (phase == MissionPhase::kNavigate && !use_ego) {
      const auto out = strategy->step(image, v, p.goal);
      strategy_cmd = out.command;
      diag = &out.diagnostics;
      if (diag->junction) {
        s.decisions.push_back({v.stamp_ns, v.position_m.head<2>(), v.yaw_rad, diag->v_ml_median,
                               diag->v_mr_median, diag->ratio, diag->decision});
      }
    } else if (phase == MissionPhase::kNavigate) {
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      ego_out = ego_strategy->step(grey, v, ego_camera, p.goal);
      strategy_cmd = ego_out->command;
      const ego::Diagnostics& d = ego_out->diagnostics;
      s.ego_decisions.push_back(ego_decision(v, d));
      ++s.ego_reason_counts[static_cast<size_t>(d.reason)];
      if (d.direction_chosen) ++s.ego_direction_counts[static_cast<size_t>(d.direction)];
    }
    if (use_ego && p.measure_clearance && v.position_m.z() > 0.2 &&
        (phase == MissionPhase::kNavigate || phase == MissionPhase::kApproach)) {
      const Clearance c = clearance_of(view.world(), v.position_m, static_cast<double>(v.stamp_ns) * 1e-9, movers);
      if (c.any_m < s.min_clearance_m) {
        s.min_clearance_m = c.any_m;
        s.min_clearance_position_m = v.position_m;
      }
      s.min_mover_clearance_m = std::min(s.min_mover_clearance_m, c.mover_m);
    }
    const Command cmd = mission.command(v, strategy_cmd);
    s.wall.navigator_s += seconds_since(t0);
    if (observer) {
      observer(FrameRecord{static_cast<int>(frame), v, image, phase, diag, cmd,
                           ego_out ? &ego_out->diagnostics : nullptr, &view.world(),
                           view.T_world_camera(body_pose(v)), ego_camera});
    }
    t0 = Clock::now();
    (void)sim.set_nav_command(to_dynamics(cmd));
    for (int i = 0; i < steps_per_frame; ++i) sim.step();
    s.wall.dynamics_s += seconds_since(t0);
  }
  return s;
}

namespace {

bool same_decision(const EgoDecision& a, const EgoDecision& b) {
  return a.reason == b.reason && a.direction_chosen == b.direction_chosen && a.direction == b.direction;
}

/// egomotion_sensors: clearance, vote counts, and one line per change of the decision.
void append_ego_summary(const MissionSummary& s, std::ostream& out) {
  out << "min_clearance_m: " << s.min_clearance_m << " at (" << s.min_clearance_position_m.x() << ", "
      << s.min_clearance_position_m.y() << ", " << s.min_clearance_position_m.z() << ")\n";
  out << "min_mover_clearance_m: " << s.min_mover_clearance_m << "\n";
  out << "ego_reasons:";
  for (int r = 0; r < ego::kReasonCount; ++r) {
    const int n = s.ego_reason_counts[static_cast<size_t>(r)];
    if (n > 0) out << " " << ego::to_string(static_cast<ego::Reason>(r)) << "=" << n;
  }
  out << "\nego_directions:";
  for (int d = 0; d < ego::kDirectionCount; ++d) {
    out << " " << ego::to_string(static_cast<ego::Direction>(d)) << "="
        << s.ego_direction_counts[static_cast<size_t>(d)];
  }
  out << "\n";
  for (size_t i = 0; i < s.ego_decisions.size(); ++i) {
    const EgoDecision& e = s.ego_decisions[i];
    if (i > 0 && same_decision(e, s.ego_decisions[i - 1])) continue;
    out << "ego: t " << static_cast<double>(e.stamp_ns) * 1e-9 << " s at (" << e.position_m.x() << ", "
        << e.position_m.y() << ", " << e.position_m.z() << ") " << ego::to_string(e.reason);
    if (e.direction_chosen) out << " -> " << ego::to_string(e.direction);
    out << " [";
    for (size_t k = 0; k < e.classes.size(); ++k) out << (k ? " " : "") << ego::to_string(e.classes[k]);
    out << "] ground " << ego::to_string(e.ground) << " " << ego::to_string(e.height_action) << "\n";
  }
}

}  // namespace

std::string format_summary(const MissionSummary& s) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << "result: " << to_string(s.result) << "\n";
  out << "goal_m: " << s.goal.x_m << " " << s.goal.y_m << "\n";
  out << "time_s: " << s.time_s << "\n";
  out << "path_length_m: " << s.path_length_m << "\n";
  out << "landing_error_m: " << s.landing_error_m << "\n";
  out << "final_position_m: " << s.final_position_m.x() << " " << s.final_position_m.y() << " "
      << s.final_position_m.z() << "\n";
  for (const auto& d : s.decisions) {
    out << "junction: t " << static_cast<double>(d.stamp_ns) * 1e-9 << " s at (" << d.position_m.x() << ", "
        << d.position_m.y() << ") v_mL " << d.v_ml << " v_mR " << d.v_mr << " ratio " << d.ratio << " -> "
        << to_string(d.choice.action) << " (straight " << d.choice.distance_m[0] << ", left " << d.choice.distance_m[1]
        << ", right " << d.choice.distance_m[2] << " m)\n";
  }
  for (const auto& t : s.transitions) {
    out << "phase: " << to_string(t.from) << " -> " << to_string(t.to) << " at "
        << static_cast<double>(t.stamp_ns) * 1e-9 << " s (" << to_string(t.reason) << ")\n";
  }
  for (const auto& e : s.events) out << "event: " << e << "\n";
  if (!s.ego_decisions.empty()) append_ego_summary(s, out);
  return out.str();
}

}  // namespace argus::nav
