#include "services/vehicle_dynamics/node.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <thread>

#include "common/app/service_cli.hpp"
#include "common/convert/geometry.hpp"
#include "common/core/error.hpp"
#include "common/core/geometry.hpp"
#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/world/world.hpp"
#include "services/vehicle_dynamics/world_collision.hpp"

namespace argus::dynamics {

std::string format_summary(const DynamicsSummary& s) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << "argus-dynamics: " << s.states << " states, " << s.simulated_s << " s simulated in "
      << s.elapsed_s << " s (" << (s.elapsed_s > 0 ? s.simulated_s / s.elapsed_s : 0.0)
      << "x real time), " << s.head_states << " head states, " << s.commands << " commands applied, " << s.rejected << " rejected";
  if (s.clock_steps > 0) out << ", " << s.clock_steps << " steps of the wall clock (stamps jump with them)";
  out << "\n";
  for (const auto& e : s.events) out << "  event: " << e << "\n";
  if (!s.failure.empty()) out << "  STOPPED EARLY: " << s.failure << "\n";
  return out.str();
}

SimulatorParams simulator_params(const config::VehicleDynamicsConfig& cfg) {
  const double ratio = cfg.physics_rate_hz() / cfg.state_rate_hz();
  if (std::fabs(ratio - std::round(ratio)) > 1e-9 || ratio < 1) {
    throw usage_error("physics_rate_hz (" + std::to_string(cfg.physics_rate_hz()) +
                      ") / state_rate_hz (" + std::to_string(cfg.state_rate_hz()) +
                      ") must be a whole number >= 1");
  }
  SimulatorParams p;
  p.dt_ns = static_cast<int64_t>(std::llround(1e9 / cfg.physics_rate_hz()));
  if (cfg.quadrotor()) {
    QuadrotorSimParams q;
    q.initial_state.position_m = {cfg.initial().x_m(), cfg.initial().y_m(), cfg.initial().z_m()};
    q.initial_state.rpy_rad.z() = geometry::deg_to_rad(cfg.initial().yaw_deg());
    p.quadrotor = q;
  }
  if (cfg.has_head()) {
    p.head = triclops_head_params();  // the only preset (seed 000's ranges, seed 001's lens)
    HeadState initial;
    initial.joints[static_cast<size_t>(HeadJoint::kPan)].position_rad = geometry::deg_to_rad(cfg.head().initial_pan_deg());
    initial.joints[static_cast<size_t>(HeadJoint::kTilt)].position_rad =
        geometry::deg_to_rad(cfg.head().initial_tilt_deg());
    initial.lens.zoom_mm = p.head->lens.zoom_mm.min;
    initial.lens.focus_dioptre = p.head->lens.focus_dioptre.min;
    initial.lens.aperture_f_number = p.head->lens.aperture_f_number.min;
    const auto& pan = p.head->joints[static_cast<size_t>(HeadJoint::kPan)];
    const auto& tilt = p.head->joints[static_cast<size_t>(HeadJoint::kTilt)];
    if (initial.joints[0].position_rad < pan.min_rad || initial.joints[0].position_rad > pan.max_rad ||
        initial.joints[1].position_rad < tilt.min_rad || initial.joints[1].position_rad > tilt.max_rad) {
      throw usage_error("head.initial_pan_deg / initial_tilt_deg: outside the head's joint limits (pan " +
                        std::to_string(geometry::rad_to_deg(pan.min_rad)) + " .. " +
                        std::to_string(geometry::rad_to_deg(pan.max_rad)) + " deg, tilt " +
                        std::to_string(geometry::rad_to_deg(tilt.min_rad)) + " .. " +
                        std::to_string(geometry::rad_to_deg(tilt.max_rad)) + " deg)");
    }
    p.head_initial = initial;
  }
  if (!p.quadrotor && !p.head) throw usage_error("quadrotor: false and no head: there is nothing to simulate");
  return p;
}

kinematics::PanTiltHeadGeometry head_geometry(const config::VehicleDynamicsConfig& cfg) {
  const auto& h = cfg.head();
  return kinematics::pan_tilt_head_at({h.x_m(), h.y_m(), h.z_m()}, geometry::deg_to_rad(h.yaw_deg()),
                                      triclops_head_params().baseline_m, h.tilt_height_m(), h.eye_forward_m());
}

bool from_msg(const msg::HeadCommand& in, const HeadState& current, HeadCommand& out) {
  out = HeadCommand{};
  JointMode mode;
  switch (in.mode()) {
    case msg::JOINT_POSITION: mode = JointMode::kPosition; break;
    case msg::JOINT_VELOCITY: mode = JointMode::kVelocity; break;
    default: return false;
  }
  const double values[kHeadJointCount] = {in.pan(), in.tilt(), in.vergence_left(), in.vergence_right()};
  for (int i = 0; i < kHeadJointCount; ++i) out.joints[static_cast<size_t>(i)] = {mode, values[i]};
  // NaN = leave the lens axis where it is heading (idl/head.idl). Focus travels in dioptres.
  out.lens = {current.lens.zoom_mm, current.lens.focus_dioptre, current.lens.aperture_f_number};
  if (!std::isnan(in.zoom_mm())) out.lens.zoom_mm = in.zoom_mm();
  if (!std::isnan(in.focus_m())) out.lens.focus_dioptre = in.focus_m() > 0 ? 1.0 / in.focus_m() : in.focus_m();
  if (!std::isnan(in.aperture_f())) out.lens.aperture_f_number = in.aperture_f();
  return true;
}

void to_msg(const HeadPlant& head, const kinematics::PanTiltHeadGeometry& g, msg::HeadState& out) {
  const HeadState& s = head.state();
  const auto j = [&](HeadJoint k) -> const JointState& { return s.joints[static_cast<size_t>(k)]; };
  out.pan_rad(j(HeadJoint::kPan).position_rad);
  out.tilt_rad(j(HeadJoint::kTilt).position_rad);
  out.vergence_left_rad(j(HeadJoint::kLeftVergence).position_rad);
  out.vergence_right_rad(j(HeadJoint::kRightVergence).position_rad);
  out.pan_rate_rps(j(HeadJoint::kPan).velocity_rad_s);
  out.tilt_rate_rps(j(HeadJoint::kTilt).velocity_rad_s);
  out.vergence_left_rate_rps(j(HeadJoint::kLeftVergence).velocity_rad_s);
  out.vergence_right_rate_rps(j(HeadJoint::kRightVergence).velocity_rad_s);
  out.zoom_mm(s.lens.zoom_mm);
  out.focus_m(focus_distance_m(s.lens.focus_dioptre));
  out.aperture_f(s.lens.aperture_f_number);
  const kinematics::EyePoses eyes = kinematics::eye_poses(
      g, {out.pan_rad(), out.tilt_rad(), out.vergence_left_rad(), out.vergence_right_rad()});
  out.T_world_left_camera(convert::to_msg(eyes.T_world_left_camera));
  out.T_world_right_camera(convert::to_msg(eyes.T_world_right_camera));
  bool at_limit = false;
  for (const auto& js : s.joints) at_limit = at_limit || js.at_limit;
  out.at_limit(at_limit);
}

bool from_msg(const msg::NavCommand& in, NavCommand& out) {
  out = NavCommand{};
  out.yaw_ref_rad = in.yaw_ref_rad();
  out.forward_speed_mps = in.forward_speed_mps();
  out.vertical_mode = in.hold_altitude() ? VerticalMode::kAltitude : VerticalMode::kVerticalSpeed;
  out.altitude_m = in.altitude_m();
  out.vertical_speed_mps = in.vertical_speed_mps();
  switch (in.mode()) {
    case msg::NAV_HOLD:
      out.forward_speed_mps = 0;
      out.vertical_mode = VerticalMode::kVerticalSpeed;
      out.vertical_speed_mps = 0;
      return true;
    case msg::NAV_FLY: return true;
    case msg::NAV_LAND: out.land = true; return true;
  }
  return false;
}

void to_msg(const QuadrotorSim& q, msg::VehicleState& out) {
  const QuadrotorState& s = q.state();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = s.position_m;
  T.linear() = geometry::quaternion_from_rpy(s.rpy_rad.x(), s.rpy_rad.y(), s.rpy_rad.z()).toRotationMatrix();
  out.T_world_body(convert::to_msg(T));
  out.velocity_world_mps({});
  out.velocity_world_mps().x(s.velocity_mps.x());
  out.velocity_world_mps().y(s.velocity_mps.y());
  out.velocity_world_mps().z(s.velocity_mps.z());
  out.angular_velocity_body_rps().x(s.body_rates_rad_s.x());
  out.angular_velocity_body_rps().y(s.body_rates_rad_s.y());
  out.angular_velocity_body_rps().z(s.body_rates_rad_s.z());
  out.euler_rpy_rad().x(s.rpy_rad.x());
  out.euler_rpy_rad().y(s.rpy_rad.y());
  out.euler_rpy_rad().z(s.rpy_rad.z());
  for (int i = 0; i < 4; ++i) out.rotor_speed_rps()[static_cast<size_t>(i)] = s.rotor_speeds_rad_s[i];
  out.landed(q.phase() == FlightPhase::kLanded);
  out.collided(q.phase() == FlightPhase::kCrashed);
}

namespace {
std::shared_ptr<const CollisionWorld> make_world(const config::VehicleDynamicsConfig& cfg) {
  const world::World w(cfg.world());
  return collision_world_of(w);
}
}  // namespace

DynamicsNode::DynamicsNode(const config::VehicleDynamicsConfig& cfg, uint32_t domain,
                           app::ShutdownSignal& shutdown)
    : cfg_(cfg),
      shutdown_(shutdown),
      lockstep_(cfg.dds().time_mode() == config::LOCKSTEP),
      steps_per_state_(std::llround(cfg.physics_rate_hz() / cfg.state_rate_hz())),
      sim_(simulator_params(cfg), make_world(cfg)),
      participant_(app::participant_options(cfg.dds(), domain, cfg.name(), &monitor_)),
      status_(participant_, cfg.name(), cfg.dds().status_period_s()),
      state_writer_(participant_, cfg.state_topic(), lockstep_ ? qos::kLossless : qos::kStateStream),
      event_writer_(participant_, cfg.event_topic(), qos::kLossless),
      command_reader_(participant_, cfg.command_topic(), lockstep_ ? qos::kLossless : qos::kStateStream,
                      dds::ReaderOptions{lockstep_ ? 4096u : 8u}),
      head_geometry_(head_geometry(cfg)) {
  if (sim_.head() != nullptr) {
    head_writer_ = std::make_unique<dds::Writer<msg::HeadStatePubSubType>>(
        participant_, cfg.head().state_topic(), lockstep_ ? qos::kLossless : qos::kStateStream);
    head_reader_ = std::make_unique<dds::Reader<msg::HeadCommandPubSubType>>(
        participant_, cfg.head().command_topic(), lockstep_ ? qos::kLossless : qos::kStateStream,
        dds::ReaderOptions{lockstep_ ? 4096u : 8u});
  }
  if (lockstep_ && cfg.lockstep_services_size() > 0) {
    master_ = std::make_unique<dds::LockstepMaster>(
        participant_, std::vector<std::string>(cfg.lockstep_services().begin(), cfg.lockstep_services().end()),
        cfg.lockstep_timeout_s());
  }
  if (sim_.quadrotor() != nullptr) {
    // Until the navigator speaks: climb to and hover at the take-off altitude (seed 002 §4).
    NavCommand hover;
    hover.yaw_ref_rad = geometry::deg_to_rad(cfg.initial().yaw_deg());
    hover.vertical_mode = VerticalMode::kAltitude;
    hover.altitude_m = cfg.takeoff_altitude_m();
    (void)sim_.set_nav_command(hover);
  }
  status_.set_state(msg::SERVICE_READY, lockstep_ ? "lockstep clock master" : "real time");
}

int64_t DynamicsNode::stamp_now(int64_t sim_stamp_ns) {
  return lockstep_ ? sim_stamp_ns : status_.wall_stamp(wall_clock_);
}

bool DynamicsNode::publish_head_state() {
  if (!head_writer_) return true;
  to_msg(*sim_.head(), head_geometry_, head_msg_);
  head_msg_.header().stamp_ns(stamp_now(sim_.stamp_ns()));
  head_msg_.header().seq(head_seq_++);
  head_msg_.header().frame_id("world");
  head_msg_.step(static_cast<uint64_t>(sim_.step_index()));
  if (!head_writer_->write(head_msg_)) return false;
  status_.add_out();
  return true;
}

bool DynamicsNode::publish_state() {
  if (sim_.quadrotor() == nullptr) return true;
  to_msg(*sim_.quadrotor(), state_msg_);
  // Lockstep: simulation time. Real time: the wall clock (DESIGN.md section 5).
  state_msg_.header().stamp_ns(stamp_now(sim_.stamp_ns()));
  state_msg_.header().seq(state_seq_++);
  state_msg_.header().frame_id("world");
  state_msg_.step(static_cast<uint64_t>(sim_.step_index()));
  if (!state_writer_.write(state_msg_)) return false;
  status_.add_out();
  return true;
}

void DynamicsNode::publish_new_events(DynamicsSummary& s) {
  const auto& events = sim_.events();
  for (; events_published_ < events.size(); ++events_published_) {
    const VehicleEvent& e = events[events_published_];
    if (e.kind == EventKind::kTakeOff) took_off_ = true;
    if (e.kind == EventKind::kLanded && took_off_) landed_after_flight_ = true;
    msg::MissionEvent m;
    m.header().stamp_ns(stamp_now(e.stamp_ns));
    m.header().seq(event_seq_++);
    m.header().frame_id("world");
    m.kind(e.kind == EventKind::kCollision ? msg::MISSION_COLLISION
           : e.kind == EventKind::kLanded  ? msg::MISSION_LANDED
                                           : msg::MISSION_TAKEOFF);
    m.position_m().x(e.position_m.x());
    m.position_m().y(e.position_m.y());
    m.position_m().z(e.position_m.z());
    std::ostringstream text;
    text.setf(std::ios::fixed);
    text.precision(2);
    text << to_string(e.kind) << " at " << time::ns_to_s(e.stamp_ns) << " s";
    if (!e.object.empty()) text << ": " << e.object;
    text << " at (" << e.position_m.x() << ", " << e.position_m.y() << ", " << e.position_m.z()
         << ") m, speed " << e.velocity_mps.norm() << " m/s";
    m.text(text.str().substr(0, 255));
    if (!event_writer_.write(m)) ARGUS_ERROR("the mission event could not be published: " << text.str());
    s.events.push_back(text.str());
    ARGUS_INFO(text.str());
  }
}

size_t DynamicsNode::commanders(const std::string& topic) const {
  size_t n = 0;
  for (const auto& t : monitor_.topics()) {
    if (t.name != topic) continue;
    for (const auto& svc : cfg_.lockstep_services()) {
      for (const auto& p : t.writer_participants) {
        if (dds::LockstepMaster::participant_of(p, svc)) {
          ++n;
          break;
        }
      }
    }
  }
  return n;
}

void DynamicsNode::note_outcome(CommandOutcome r, DynamicsSummary& s) {
  if (r != CommandOutcome::kAccepted && r != CommandOutcome::kClamped) {
    ++s.rejected;
    status_.add_input_error();
  } else {
    ++s.commands;
  }
}

template <class PubSub, class Apply>
std::string DynamicsNode::take_commands(dds::Reader<PubSub>& reader, const std::string& topic, Apply apply,
                                        DynamicsSummary& s) {
  // Lockstep: a service's StepDone and its command travel on different topics, in no fixed
  // order; the command of this step must be in before the step is integrated.
  const size_t want = master_ ? commanders(topic) : 0;
  size_t for_this_step = 0;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::nanoseconds(time::s_to_ns(cfg_.lockstep_timeout_s()));
  typename PubSub::type in;
  for (;;) {
    const bool got = for_this_step < want ? reader.take(in, nullptr, std::chrono::milliseconds(100))
                                          : reader.take(in);
    if (!got) {
      if (for_this_step >= want) break;
      if (shutdown_.requested()) return "";
      if (std::chrono::steady_clock::now() > deadline) {
        return "the command on '" + topic + "' of the step at t = " + std::to_string(time::ns_to_s(sim_.stamp_ns())) +
               " s did not arrive (" + std::to_string(for_this_step) + " of " + std::to_string(want) +
               " commanding services)";
      }
      continue;
    }
    status_.add_in();
    if (in.header().stamp_ns() == sim_.stamp_ns()) ++for_this_step;
    note_outcome(apply(in), s);
  }
  return "";
}

std::string DynamicsNode::apply_commands(DynamicsSummary& s) {
  NavCommand nav;
  auto why = take_commands(
      command_reader_, cfg_.command_topic(),
      [&](const msg::NavCommand& in) {
        if (!from_msg(in, nav)) return CommandOutcome::kRejectedInvalid;
        const CommandOutcome r = sim_.set_nav_command(nav);
        if (!got_command_ && (r == CommandOutcome::kAccepted || r == CommandOutcome::kClamped)) {
          got_command_ = true;
          ARGUS_INFO("navigator in control");
        }
        return r;
      },
      s);
  if (!why.empty() || !head_reader_) return why;
  return take_commands(
      *head_reader_, cfg_.head().command_topic(),
      [&](const msg::HeadCommand& in) {
        // Lockstep: a command stamped later than this step waits for its stamp (the gaze
        // controller sends the 10 ms commands of a whole frame interval at once, seed 001
        // §2.3); its outcome is counted when it applies.
        if (lockstep_ && in.header().stamp_ns() > sim_.stamp_ns()) {
          pending_head_.push_back(in);
          return CommandOutcome::kAccepted;
        }
        return apply_head_command(in);
      },
      s);
}

CommandOutcome DynamicsNode::apply_head_command(const msg::HeadCommand& in) {
  HeadCommand head;
  if (!from_msg(in, sim_.head()->state(), head)) return CommandOutcome::kRejectedInvalid;
  const CommandOutcome r = sim_.set_head_command(head);
  if (!got_head_command_ && (r == CommandOutcome::kAccepted || r == CommandOutcome::kClamped)) {
    got_head_command_ = true;
    ARGUS_INFO("gaze controller in control of the head");
  }
  return r;
}

void DynamicsNode::apply_due_head_commands(DynamicsSummary& s) {
  // In stamp order (stable: of two with one stamp the later sent wins, as on arrival).
  std::stable_sort(pending_head_.begin(), pending_head_.end(), [](const msg::HeadCommand& a, const msg::HeadCommand& b) {
    return a.header().stamp_ns() < b.header().stamp_ns();
  });
  size_t n = 0;
  while (n < pending_head_.size() && pending_head_[n].header().stamp_ns() <= sim_.stamp_ns()) {
    const CommandOutcome r = apply_head_command(pending_head_[n++]);
    if (r != CommandOutcome::kAccepted && r != CommandOutcome::kClamped) {
      // Counted once: take_commands counted it as applied when it was queued.
      --s.commands;
      ++s.rejected;
      status_.add_input_error();
    }
  }
  pending_head_.erase(pending_head_.begin(), pending_head_.begin() + static_cast<std::ptrdiff_t>(n));
}

DynamicsSummary DynamicsNode::run() {
  DynamicsSummary s;
  const auto start = std::chrono::steady_clock::now();
  const auto stop = [&] { return shutdown_.requested(); };
  if (master_) {
    // Ready: every lockstep service READY, and the state writer matched to each of their
    // state readers that discovery shows (state 0 must reach them).
    const auto lockstep_readers = [&](const std::string& topic) {
      int readers = 0;
      for (const auto& t : monitor_.topics()) {
        if (t.name != topic) continue;
        for (const auto& p : t.reader_participants) {
          for (const auto& svc : cfg_.lockstep_services()) readers += dds::LockstepMaster::participant_of(p, svc) ? 1 : 0;
        }
      }
      return readers;
    };
    const auto readers_matched = [&](const std::set<std::string>&) {
      if (state_writer_.matched() < lockstep_readers(cfg_.state_topic())) return false;
      return !head_writer_ || head_writer_->matched() >= lockstep_readers(cfg_.head().state_topic());
    };
    s.failure = master_->wait_ready(stop, readers_matched);
    if (!s.failure.empty()) return s;
  }
  if (cfg_.wait_for_subscribers() > 0) {
    const int want = static_cast<int>(cfg_.wait_for_subscribers());
    // The vehicle state, or the head state of a head-only simulation.
    const bool head_only = sim_.quadrotor() == nullptr;
    ARGUS_INFO("waiting for " << want << " subscriber(s) on '"
                              << (head_only ? cfg_.head().state_topic() : cfg_.state_topic()) << "'");
    while (!stop() && !(head_only ? head_writer_->wait_for_matched(want, std::chrono::milliseconds(100))
                                  : state_writer_.wait_for_matched(want, std::chrono::milliseconds(100)))) {
    }
  }
  status_.set_state(msg::SERVICE_RUNNING, lockstep_ ? "lockstep" : "real time");
  const int64_t period_ns = steps_per_state_ * sim_.dt_ns();
  const int64_t end_step = cfg_.duration_s() > 0
                               ? static_cast<int64_t>(std::llround(cfg_.duration_s() * cfg_.physics_rate_hz()))
                               : -1;
  auto next_wall = std::chrono::steady_clock::now();
  for (;;) {
    if (!publish_state()) {
      s.failure = "the state of step " + std::to_string(sim_.step_index()) + " could not be published";
      break;
    }
    if (!publish_head_state()) {
      s.failure = "the head state of step " + std::to_string(sim_.step_index()) + " could not be published";
      break;
    }
    if (sim_.quadrotor() != nullptr) ++s.states;
    if (head_writer_) ++s.head_states;
    publish_new_events(s);
    const bool over = (cfg_.stop_on_collision() && sim_.mission_over()) ||
                      (cfg_.stop_on_landing() && landed_after_flight_) ||
                      (end_step >= 0 && sim_.step_index() >= end_step);
    if (master_) {
      if (auto why = master_->wait_for_stamp(lockstep_ ? sim_.stamp_ns() : 0, stop); !why.empty()) {
        s.failure = why;
        break;
      }
    }
    if (over || stop()) break;
    if (!lockstep_) {
      next_wall += std::chrono::nanoseconds(period_ns);
      if (shutdown_.wait_for(next_wall - std::chrono::steady_clock::now())) break;
    }
    if (auto why = apply_commands(s); !why.empty()) {
      s.failure = why;
      break;
    }
    for (int64_t i = 0; i < steps_per_state_; ++i) {
      if (!pending_head_.empty()) apply_due_head_commands(s);
      sim_.step();
    }
  }
  s.simulated_s = time::ns_to_s(sim_.stamp_ns());
  s.clock_steps = status_.clock_steps();
  s.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  (void)state_writer_.wait_for_acknowledgments(std::chrono::milliseconds(2000));
  (void)event_writer_.wait_for_acknowledgments(std::chrono::milliseconds(2000));
  if (head_writer_) (void)head_writer_->wait_for_acknowledgments(std::chrono::milliseconds(2000));
  status_.set_state(msg::SERVICE_STOPPING, "simulation ended");
  return s;
}

}  // namespace argus::dynamics
