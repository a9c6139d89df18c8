#pragma once
// What a recorded mission did (`argus report mission`): the result, time, path length and
// landing error of the summary, and the picture a person wants: the path drawn over
// the city map, coloured by mission phase, with every junction decision marked. Pure: the
// caller reads the recording into a MissionLog; nothing here touches DDS or files except
// write_png in common/viz.

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/world/world.hpp"
#include "services/uav_navigator/core/types.hpp"

namespace argus::nav::report {

struct StateSample {
  double t_s = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0;
  bool landed = false;
  bool collided = false;
};

/// Phase of the navigator at a time (from nav/diagnostics), as in idl/navigation.idl NavPhase.
enum class Phase { kTakeOff = 0, kNavigate, kApproach, kLand, kDone, kFailed };

struct PhaseSample {
  double t_s = 0;
  Phase phase = Phase::kTakeOff;
};

struct JunctionSample {
  double t_s = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  std::string action;             ///< straight, left, right
  double distance_straight_m = 0, distance_left_m = 0, distance_right_m = 0;
  double v_ml = 0, v_mr = 0, ratio = 0;
};

enum class EventKind { kTakeOff, kCollision, kLanded, kGoalReached };

struct EventSample {
  double t_s = 0;
  EventKind kind = EventKind::kTakeOff;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  std::string text;
};

/// Everything a report needs, in time order.
struct MissionLog {
  std::vector<StateSample> states;
  std::vector<PhaseSample> phases;
  std::vector<JunctionSample> junctions;
  std::vector<EventSample> events;
  std::optional<Goal> goal;       ///< from the diagnostics; absent: the navigator never ran
  std::string strategy;
};

enum class Result { kReached, kCollided, kTimeout };
[[nodiscard]] const char* to_string(Result r);

struct MissionSummary {
  Result result = Result::kTimeout;
  double time_s = 0;                      ///< simulated time of the end (landing, collision, last state)
  double path_length_m = 0;               ///< horizontal, state to state
  std::optional<double> landing_error_m;  ///< horizontal landing point – goal; absent: no landing
  double final_distance_m = -1;           ///< horizontal, last state – goal (−1: no goal)
  std::string collision;                  ///< what was hit
};

/// Makes every time relative to the first vehicle state: a lockstep run starts at 0 already;
/// a real-time run carries wall-clock stamps. No states: unchanged.
void rebase_times(MissionLog& log);

/// Reached: landed (a landing event, or the navigator's goal event) within `land_radius_m`
/// of the goal; collided: a collision event or a state marked collided; otherwise timeout.
[[nodiscard]] MissionSummary summarize(const MissionLog& log, double land_radius_m = 1.0);

/// The summary as the issue asks: first line `result: reached|collided|timeout`, then time,
/// path length, `landing_error_m: X`, then the junction decisions.
[[nodiscard]] std::string format_summary(const MissionSummary& s, const MissionLog& log);

struct MapOptions {
  int max_side_px = 1100;   ///< the longer side of the picture
  double margin_m = 25;     ///< around the path and the goal
};

/// The path over a top view of `world` (buildings, walls, cars; streets and lots as ground),
/// coloured by phase, start, goal (with the landing circle), landing point or collision, and
/// every junction decision with its action. BGR, CV_8UC3.
[[nodiscard]] cv::Mat draw_mission_map(const MissionLog& log, const MissionSummary& summary, const world::World& world,
                                       const MapOptions& options = {});

}  // namespace argus::nav::report
