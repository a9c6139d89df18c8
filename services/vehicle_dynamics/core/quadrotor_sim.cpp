#include "services/vehicle_dynamics/core/quadrotor_sim.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "common/core/error.hpp"
#include "common/core/geometry.hpp"
#include "common/core/time.hpp"
#include "services/vehicle_dynamics/core/param_checks.hpp"

namespace argus::dynamics {

namespace {

void require(bool ok, const char* field, const char* what) { require_param("QuadrotorSimParams", ok, field, what); }

}  // namespace

void validate(const QuadrotorSimParams& p) {
  validate(p.vehicle);
  validate(p.controller);
  require(p.initial_state.all_finite(), "initial_state", "must be finite");
  require(p.integrator == Integrator::kRk4 || p.integrator == Integrator::kEuler, "integrator",
          "unknown value");
  require(std::isfinite(p.rest_height_m) && p.rest_height_m >= 0.0, "rest_height_m",
          "must be >= 0");
  require(positive(p.max_touchdown_speed_mps), "max_touchdown_speed_mps", "must be > 0");
  require(positive(p.max_touchdown_horizontal_speed_mps), "max_touchdown_horizontal_speed_mps",
          "must be > 0");
  require(positive(p.max_touchdown_tilt_rad), "max_touchdown_tilt_rad", "must be > 0");
  require(positive(p.landed_speed_mps), "landed_speed_mps", "must be > 0");
  require(std::isfinite(p.landed_confirm_s) && p.landed_confirm_s >= 0.0, "landed_confirm_s",
          "must be >= 0");
}

QuadrotorSim::QuadrotorSim(const QuadrotorSimParams& params,
                           std::shared_ptr<const CollisionWorld> world)
    : params_([&] {
        validate(params);
        return params;
      }()),
      world_(std::move(world)),
      model_(params_.vehicle, params_.initial_state),
      controller_(params_.controller, params_.vehicle) {
  QuadrotorState s = model_.state();
  cmd_.yaw_ref_rad = s.rpy_rad.z();
  cmd_.altitude_m = s.position_m.z();
  if (world_ != nullptr) {
    const double ground = world_->ground_height_m(s.position_m.x(), s.position_m.y()) +
                          params_.rest_height_m;
    if (s.position_m.z() <= ground) {
      // Starts at rest on the ground, motors idle.
      s.position_m.z() = ground;
      s.velocity_mps.setZero();
      s.rpy_rad.x() = 0.0;
      s.rpy_rad.y() = 0.0;
      s.body_rates_rad_s.setZero();
      s.rotor_speeds_rad_s.setConstant(params_.vehicle.min_rotor_speed_rad_s);
      model_.set_state(s);
      phase_ = FlightPhase::kLanded;
      in_contact_ = true;
      cmd_.land = true;
      cmd_.altitude_m = ground;
    }
  }
}

CommandOutcome QuadrotorSim::set_command(const NavCommand& cmd) {
  if (phase_ == FlightPhase::kCrashed) return CommandOutcome::kIgnoredCrashed;
  if (cmd.vertical_mode != VerticalMode::kAltitude &&
      cmd.vertical_mode != VerticalMode::kVerticalSpeed) {
    ++rejected_;
    return CommandOutcome::kRejectedInvalid;
  }
  if (!is_valid(cmd)) {
    ++rejected_;
    return CommandOutcome::kRejectedNonFinite;
  }
  cmd_ = cmd;
  return CommandOutcome::kAccepted;
}

VehicleEvent QuadrotorSim::crash(EventKind kind, const Eigen::Vector3d& velocity,
                                 const Eigen::Vector3d& contact, std::string object, int id) {
  VehicleEvent e;
  e.kind = kind;
  e.position_m = model_.state().position_m;
  e.velocity_mps = velocity;
  e.contact_point_m = contact;
  e.object = std::move(object);
  e.object_id = id;
  QuadrotorState s = model_.state();
  s.velocity_mps.setZero();
  s.body_rates_rad_s.setZero();
  s.rotor_speeds_rad_s.setZero();
  model_.set_state(s);
  phase_ = FlightPhase::kCrashed;
  return e;
}

std::optional<VehicleEvent> QuadrotorSim::check_collision(const Eigen::Vector3d& velocity, double t_s) {
  const QuadrotorState& s = model_.state();
  const double l = params_.vehicle.arm_length_m;
  const Eigen::Matrix3d r =
      geometry::quaternion_from_rpy(s.rpy_rad.x(), s.rpy_rad.y(), s.rpy_rad.z())
          .toRotationMatrix();
  // Centre and rotor hubs 1..4 at (+l,0,0), (0,−l,0), (−l,0,0), (0,+l,0) in the body frame.
  const std::array<Eigen::Vector3d, 5> points = {
      s.position_m, s.position_m + l * r.col(0), s.position_m - l * r.col(1),
      s.position_m - l * r.col(0), s.position_m + l * r.col(1)};
  for (const Eigen::Vector3d& p : points) {
    if (auto hit = world_->obstacle_at(p, t_s)) {
      return crash(EventKind::kCollision, velocity, p, hit->name, hit->id);
    }
  }
  return std::nullopt;
}

std::optional<VehicleEvent> QuadrotorSim::handle_ground(const Eigen::Vector3d& velocity,
                                                        double dt_s) {
  QuadrotorState s = model_.state();
  const double ground =
      world_->ground_height_m(s.position_m.x(), s.position_m.y()) + params_.rest_height_m;
  if (s.position_m.z() > ground) {
    in_contact_ = false;
    landed_timer_s_ = 0.0;
    return std::nullopt;
  }
  const double horizontal = std::hypot(velocity.x(), velocity.y());
  const bool hard = -velocity.z() > params_.max_touchdown_speed_mps ||
                    horizontal > params_.max_touchdown_horizontal_speed_mps ||
                    std::abs(s.rpy_rad.x()) > params_.max_touchdown_tilt_rad ||
                    std::abs(s.rpy_rad.y()) > params_.max_touchdown_tilt_rad;
  if (hard) {
    const Eigen::Vector3d contact(s.position_m.x(), s.position_m.y(), ground - params_.rest_height_m);
    return crash(EventKind::kCollision, velocity, contact, "ground", -1);
  }
  // Inelastic contact: at rest on the ground, level, heading kept.
  s.position_m.z() = ground;
  s.velocity_mps.setZero();
  s.rpy_rad.x() = 0.0;
  s.rpy_rad.y() = 0.0;
  s.body_rates_rad_s.setZero();
  model_.set_state(s);
  in_contact_ = true;

  if (cmd_.land && velocity.norm() < params_.landed_speed_mps) {
    landed_timer_s_ += dt_s;
  } else {
    landed_timer_s_ = 0.0;
  }
  if (cmd_.land && landed_timer_s_ >= params_.landed_confirm_s) {
    phase_ = FlightPhase::kLanded;
    landed_timer_s_ = 0.0;
    controller_.idle();
    s.rotor_speeds_rad_s.setConstant(params_.vehicle.min_rotor_speed_rad_s);
    model_.set_state(s);
    VehicleEvent e;
    e.kind = EventKind::kLanded;
    e.position_m = s.position_m;
    e.velocity_mps = velocity;
    e.contact_point_m = s.position_m - Eigen::Vector3d(0.0, 0.0, params_.rest_height_m);
    e.object = "ground";
    return e;
  }
  return std::nullopt;
}

std::optional<VehicleEvent> QuadrotorSim::step(double dt_s, int64_t step_after,
                                               int64_t stamp_after_ns) {
  std::optional<VehicleEvent> event;
  const auto label = [&](std::optional<VehicleEvent> e) {
    if (e) {
      e->step = step_after;
      e->stamp_ns = stamp_after_ns;
    }
    return e;
  };
  if (phase_ == FlightPhase::kCrashed) return std::nullopt;

  if (phase_ == FlightPhase::kLanded) {
    if (cmd_.land) {
      controller_.idle();
      return std::nullopt;  // at rest, motors idle
    }
    phase_ = FlightPhase::kFlying;
    VehicleEvent e;
    e.kind = EventKind::kTakeOff;
    e.position_m = model_.state().position_m;
    event = e;
  }

  // Resting on the ground: hold the integrators at zero so they do not wind up.
  if (in_contact_) controller_.reset();
  const ControllerOutput& out = controller_.update(cmd_, model_.state(), dt_s);
  const QuadrotorState before = model_.state();
  model_.step(out.rotor_command_rad_s, dt_s, params_.integrator);
  if (!model_.state().all_finite()) {
    ++numeric_faults_;
    model_.set_state(before);
    return label(event);
  }
  if (world_ == nullptr) return label(event);

  const Eigen::Vector3d velocity = model_.state().velocity_mps;
  if (auto hit = check_collision(velocity, time::ns_to_s(stamp_after_ns))) return label(hit);
  if (auto ground = handle_ground(velocity, dt_s)) return label(ground);
  return label(event);
}

}  // namespace argus::dynamics
