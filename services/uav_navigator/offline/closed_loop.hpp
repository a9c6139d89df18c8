#pragma once
// The whole uav_mission in one process, without DDS: the synthetic city rendered by the same
// WorldView as the `synthetic:city_forward` camera, the seed 002 quadrotor of vehicle_dynamics
// at 1 kHz, and argus-nav's mission logic + flow_junction strategy at 25 Hz, wired as the
// lockstep scenario wires them:
//
//   state k ──► render(T_world_body · T_body_camera, t_k) ──► mission.update / strategy.step
//        ▲                                                              │ command (stamp t_k)
//        └──────── 40 physics steps ◄── simulator.set_nav_command ◄─────┘
//
// Deterministic: the same params give bit-identical summaries (no threads, no clock).
// Used by the closed-loop tests and by tools (tuning, mission reports).

#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/world/world.hpp"
#include "services/uav_navigator/core/egomotion_sensors/strategy.hpp"
#include "services/uav_navigator/core/flow_junction/flow_junction.hpp"
#include "services/uav_navigator/core/mission/mission.hpp"
#include "services/uav_navigator/core/types.hpp"
#include "world.pb.h"

namespace argus::nav {

/// Which strategy of argus-nav flies the navigate phase (issue 8: "two strategies, chosen in
/// config").
enum class StrategyKind { kFlowJunction, kEgomotionSensors };
[[nodiscard]] std::string_view to_string(StrategyKind k);

struct ClosedLoopParams {
  config::WorldConfig world;  ///< empty: the default city, seed 1
  // The forward camera, as deploy/uav/camera_forward.pbtxt.
  int width_px = 640;
  int height_px = 480;
  double hfov_rad = 1.0471975511965976;      ///< 60°
  double camera_forward_m = 0.2;             ///< mount along body x
  double camera_pitch_down_rad = 0.0872664626;  ///< 5°
  // The vehicle, as deploy/uav/dynamics.pbtxt.
  Eigen::Vector3d start_position_m{20.0, 0.0, 0.0};  ///< on the ground in street 0
  double start_yaw_rad = 0.0;                        ///< facing east
  double takeoff_altitude_m = 10.0;                  ///< hover command before the navigator
  double physics_rate_hz = 1000.0;
  double frame_rate_hz = 25.0;                       ///< state and camera rate
  // The navigator.
  Goal goal;
  MissionParams mission;
  FlowJunctionParams strategy;
  /// Set strategy.derotate_fx_px from the camera when it is 0 (see flow_junction.hpp).
  bool derotate_with_camera = true;
  /// Simulated time after which the run stops as a timeout [s].
  double timeout_s = 900.0;
  /// One path point every this many frames (the last frame is always kept).
  int path_every_frames = 5;
  // Added for the second strategy; the defaults keep the flow_junction missions unchanged.
  StrategyKind strategy_kind = StrategyKind::kFlowJunction;
  /// Used when strategy_kind is kEgomotionSensors; it gets the grey image and the camera
  /// (intrinsics of the rendered camera, camera_pitch_down_rad, camera_forward_m).
  ego::EgomotionSensorsParams ego_strategy;
  /// Measure the clearance (distance from the vehicle centre to the nearest box or mover of
  /// the world, ground truth) of every airborne navigate/approach frame: for scoring only,
  /// never given to the strategy.
  bool measure_clearance = true;
};

/// One frame's decision of the egomotion_sensors strategy (seed 000 §6.3), as recorded.
struct EgoDecision {
  int64_t stamp_ns = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0;
  ego::Reason reason = ego::Reason::kFirstFrame;
  bool direction_chosen = false;
  ego::Direction direction = ego::Direction::kForward;
  std::array<ego::DistanceClass, ego::kSensorCount> classes{};
  ego::DistanceClass ground = ego::DistanceClass::kMedium;
  ego::HeightAction height_action = ego::HeightAction::kNoChange;
  std::size_t dynamic_points = 0;
};

enum class MissionResult { kReached, kCollided, kTimeout };
[[nodiscard]] std::string_view to_string(MissionResult r);

struct PathPoint {
  double t_s = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0;
  MissionPhase phase = MissionPhase::kTakeOff;
};

/// Wall time spent in each stage of the loop, for the mission benchmark
/// (tests/bench/mission_bench.cpp). The only non-deterministic part of the summary: neither
/// format_summary nor the determinism tests look at it.
struct StageWallTimes {
  double render_s = 0;     ///< the camera: rendering the frame of each state
  double navigator_s = 0;  ///< mission logic and strategy
  double dynamics_s = 0;   ///< the simulator's steps between frames (1 kHz physics)
};

struct MissionSummary {
  MissionResult result = MissionResult::kTimeout;
  double time_s = 0;             ///< simulated time at the end
  double path_length_m = 0;      ///< horizontal, summed frame to frame
  double landing_error_m = -1;   ///< horizontal distance landing point–goal; −1: did not land
  Eigen::Vector3d final_position_m = Eigen::Vector3d::Zero();
  Goal goal;
  int frames = 0;
  std::vector<JunctionDecision> decisions;
  std::vector<MissionTransition> transitions;
  std::vector<std::string> events;  ///< vehicle events (take-off, landed, collision: what)
  std::vector<PathPoint> path;
  StageWallTimes wall;
  // egomotion_sensors only (empty / zero for flow_junction):
  std::vector<EgoDecision> ego_decisions;  ///< every navigate frame
  /// Navigate frames per reason (index = ego::Reason) and per chosen direction.
  std::array<int, ego::kReasonCount> ego_reason_counts{};
  std::array<int, ego::kDirectionCount> ego_direction_counts{};
  // Ground-truth clearance (measure_clearance), navigate/approach frames; +inf: not measured.
  double min_clearance_m = std::numeric_limits<double>::infinity();  ///< any box or mover
  double min_mover_clearance_m = std::numeric_limits<double>::infinity();
  Eigen::Vector3d min_clearance_position_m = Eigen::Vector3d::Zero();
};

/// What an observer sees of every frame (for tuning and reports); the references are valid
/// during the call only. `diagnostics` is null outside the navigate phase.
struct FrameRecord {
  int frame = 0;
  const VehicleView& view;
  const cv::Mat& image;
  MissionPhase phase;
  const FlowJunctionDiagnostics* diagnostics;  ///< flow_junction only
  const Command& command;
  const ego::Diagnostics* ego_diagnostics = nullptr;  ///< egomotion_sensors only
  /// Ground truth for tests: the world and the forward camera's pose and model this frame
  /// was rendered with (camera frame x right, y down, z forward).
  const world::World* world = nullptr;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  ForwardCamera camera;
};
using FrameObserver = std::function<void(const FrameRecord&)>;

/// Runs one mission. Throws argus::Error (usage) for bad params (world, rates, navigator).
[[nodiscard]] MissionSummary run_closed_loop(const ClosedLoopParams& params, const FrameObserver& observer = {});

/// The summary as the issue wants it: first line `result: reached|collided|timeout`, then
/// `time_s`, `path_length_m`, `landing_error_m`, one line per junction decision; for
/// egomotion_sensors also the clearance, the vote counts and one line per change of decision.
[[nodiscard]] std::string format_summary(const MissionSummary& s);

}  // namespace argus::nav
