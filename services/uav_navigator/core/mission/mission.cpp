#include "services/uav_navigator/core/mission/mission.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/core/error.hpp"

namespace argus::nav {

std::string_view to_string(MissionPhase phase) {
  switch (phase) {
    case MissionPhase::kTakeOff: return "take-off";
    case MissionPhase::kNavigate: return "navigate";
    case MissionPhase::kApproach: return "approach";
    case MissionPhase::kLand: return "land";
    case MissionPhase::kDone: return "done";
    case MissionPhase::kFailed: return "failed";
  }
  return "unknown";
}

std::string_view to_string(TransitionReason reason) {
  switch (reason) {
    case TransitionReason::kReachedCruiseAltitude: return "reached cruise altitude";
    case TransitionReason::kWithinApproachRadius: return "within approach radius of the goal";
    case TransitionReason::kWithinLandRadius: return "within land radius of the goal";
    case TransitionReason::kLanded: return "landed";
    case TransitionReason::kCollided: return "collided";
  }
  return "unknown";
}

namespace {
void require(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw usage_error("mission params: " + field + " " + why);
}
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

void validate(const MissionParams& p) {
  require(positive(p.cruise_altitude_m), "cruise_altitude_m", "must be > 0");
  require(positive(p.altitude_tolerance_m), "altitude_tolerance_m", "must be > 0");
  require(positive(p.climb_settled_speed_mps), "climb_settled_speed_mps", "must be > 0");
  require(positive(p.land_radius_m), "land_radius_m", "must be > 0");
  require(std::isfinite(p.approach_radius_m) && p.approach_radius_m > p.land_radius_m,
          "approach_radius_m", "must be finite and above land_radius_m");
  require(positive(p.approach_speed_mps), "approach_speed_mps", "must be > 0");
  require(positive(p.approach_speed_gain_per_s), "approach_speed_gain_per_s", "must be > 0");
  require(positive(p.approach_turn_in_place_rad) && p.approach_turn_in_place_rad < std::numbers::pi,
          "approach_turn_in_place_rad", "must be in (0, pi)");
  require(std::isfinite(p.land_speed_gain_per_s) && p.land_speed_gain_per_s >= 0.0,
          "land_speed_gain_per_s", "must be >= 0");
  require(std::isfinite(p.land_max_speed_mps) && p.land_max_speed_mps >= 0.0,
          "land_max_speed_mps", "must be >= 0");
}

double horizontal_distance_m(const Eigen::Vector3d& position_m, const Goal& goal) {
  return std::hypot(goal.x_m - position_m.x(), goal.y_m - position_m.y());
}

double angle_diff_rad(double a_rad, double b_rad) {
  double d = std::remainder(a_rad - b_rad, 2.0 * std::numbers::pi);
  if (d <= -std::numbers::pi) d += 2.0 * std::numbers::pi;
  return d;
}

Mission::Mission(const MissionParams& params, const Goal& goal) : params_(params), goal_(goal) {
  validate(params_);
  if (!std::isfinite(goal.x_m) || !std::isfinite(goal.y_m)) throw usage_error("mission: goal is not finite");
}

void Mission::go(MissionPhase to, TransitionReason why, const VehicleView& view) {
  last_ = MissionTransition{phase_, to, why, view.stamp_ns, view.position_m,
                            horizontal_distance_m(view.position_m, goal_)};
  phase_ = to;
  if (to == MissionPhase::kLand) land_yaw_rad_ = view.yaw_rad;
}

MissionPhase Mission::update(const VehicleView& view) {
  last_.reset();
  if (!takeoff_yaw_rad_) takeoff_yaw_rad_ = view.yaw_rad;
  if (finished()) return phase_;
  if (view.collided) {
    go(MissionPhase::kFailed, TransitionReason::kCollided, view);
    return phase_;
  }
  const double d = horizontal_distance_m(view.position_m, goal_);
  switch (phase_) {
    case MissionPhase::kTakeOff:
      if (!view.landed && std::fabs(view.position_m.z() - params_.cruise_altitude_m) < params_.altitude_tolerance_m &&
          std::fabs(view.velocity_world_mps.z()) < params_.climb_settled_speed_mps) {
        go(MissionPhase::kNavigate, TransitionReason::kReachedCruiseAltitude, view);
      }
      break;
    case MissionPhase::kNavigate:
      if (d < params_.approach_radius_m) go(MissionPhase::kApproach, TransitionReason::kWithinApproachRadius, view);
      break;
    case MissionPhase::kApproach:
      if (d < params_.land_radius_m) go(MissionPhase::kLand, TransitionReason::kWithinLandRadius, view);
      break;
    case MissionPhase::kLand:
      if (view.landed) go(MissionPhase::kDone, TransitionReason::kLanded, view);
      break;
    case MissionPhase::kDone:
    case MissionPhase::kFailed: break;
  }
  return phase_;
}

Command Mission::command(const VehicleView& view, const Command& strategy_command) const {
  Command c;
  c.mode = CommandMode::kFly;
  c.hold_altitude = true;
  c.altitude_m = params_.cruise_altitude_m;
  c.yaw_ref_rad = view.yaw_rad;
  const Eigen::Vector2d to_goal(goal_.x_m - view.position_m.x(), goal_.y_m - view.position_m.y());
  switch (phase_) {
    case MissionPhase::kTakeOff:
      // Seed 002 §4: vertical take-off under the altitude PID, heading kept.
      c.yaw_ref_rad = takeoff_yaw_rad_.value_or(view.yaw_rad);
      c.forward_speed_mps = 0.0;
      return c;
    case MissionPhase::kNavigate: return strategy_command;
    case MissionPhase::kApproach: {
      // Seed 002 §4: "averts its heading to the destination and proceeds to go ahead".
      c.yaw_ref_rad = std::atan2(to_goal.y(), to_goal.x());
      const double err = std::fabs(angle_diff_rad(c.yaw_ref_rad, view.yaw_rad));
      c.forward_speed_mps = err > params_.approach_turn_in_place_rad
                                ? 0.0
                                : std::min(params_.approach_speed_mps, params_.approach_speed_gain_per_s * to_goal.norm());
      return c;
    }
    case MissionPhase::kLand: {
      // Heading frozen (the bearing to a goal under the vehicle is meaningless); the speed
      // along it keeps closing the remaining along-track error while descending.
      c.mode = CommandMode::kLand;
      c.yaw_ref_rad = land_yaw_rad_;
      const double along = to_goal.dot(Eigen::Vector2d(std::cos(land_yaw_rad_), std::sin(land_yaw_rad_)));
      c.forward_speed_mps = std::clamp(params_.land_speed_gain_per_s * along, -params_.land_max_speed_mps,
                                       params_.land_max_speed_mps);
      c.hold_altitude = false;
      c.vertical_speed_mps = 0.0;
      return c;
    }
    case MissionPhase::kDone:
      c.mode = CommandMode::kLand;
      c.yaw_ref_rad = land_yaw_rad_;
      c.hold_altitude = false;
      return c;
    case MissionPhase::kFailed:
      c.mode = CommandMode::kHold;
      c.hold_altitude = false;
      return c;
  }
  return c;
}

}  // namespace argus::nav
