#pragma once
// Lockstep-friendly simulator of the vehicle_dynamics service (DESIGN.md §5): one fixed
// step dt, a step index k and the simulation time stamp_ns(k) = start_stamp_ns + k·dt_ns
// (integer nanoseconds: no drift). It owns the plants the configuration enables (the
// quadrotor of seed 002, the binocular head of seeds 000/001) and steps them together.
//
// Use from a node:
//   Simulator sim(params, world);
//   loop:  sim.set_nav_command(...) / sim.set_head_command(...)   (commands for step k)
//          sim.step();                                             (k → k+1)
//          publish sim.quadrotor()->state(), sim.head()->state() with sim.stamp_ns()
//          publish sim.events() from the last index published
//
// No threads, no clock, no I/O: the same parameters and the same command sequence give
// bit-identical states.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "services/vehicle_dynamics/core/collision_world.hpp"
#include "services/vehicle_dynamics/core/head_plant.hpp"
#include "services/vehicle_dynamics/core/quadrotor_sim.hpp"
#include "services/vehicle_dynamics/core/status.hpp"

namespace argus::dynamics {

struct SimulatorParams {
  int64_t dt_ns = 1'000'000;    ///< fixed step [ns]; default 1 ms (1 kHz, the issue's rate)
  int64_t start_stamp_ns = 0;   ///< simulation time of step 0 [ns]
  std::optional<QuadrotorSimParams> quadrotor;  ///< absent = no quadrotor
  std::optional<HeadParams> head;               ///< absent = no head
  std::optional<HeadState> head_initial;        ///< absent = the plant's default (joints at 0)
};

class Simulator {
 public:
  /// Throws argus::Error (usage) for dt_ns <= 0, a negative start stamp or invalid plant
  /// parameters. `world` is used by the quadrotor (null = free space).
  explicit Simulator(const SimulatorParams& params,
                     std::shared_ptr<const CollisionWorld> world = nullptr);

  CommandOutcome set_nav_command(const NavCommand& cmd);
  CommandOutcome set_head_command(const HeadCommand& cmd);

  /// k → k+1.
  void step();

  [[nodiscard]] int64_t step_index() const { return k_; }
  [[nodiscard]] int64_t stamp_ns() const { return params_.start_stamp_ns + k_ * params_.dt_ns; }
  [[nodiscard]] int64_t dt_ns() const { return params_.dt_ns; }
  [[nodiscard]] double dt_s() const { return dt_s_; }

  /// nullptr when the plant is not configured.
  [[nodiscard]] const QuadrotorSim* quadrotor() const { return quad_ ? &*quad_ : nullptr; }
  [[nodiscard]] const HeadPlant* head() const { return head_ ? &*head_ : nullptr; }

  /// Every event so far, in order (few: take-off, landing, one collision).
  [[nodiscard]] const std::vector<VehicleEvent>& events() const { return events_; }
  /// True once the quadrotor has crashed (the mission is over; steps still advance time).
  [[nodiscard]] bool mission_over() const {
    return quad_ && quad_->phase() == FlightPhase::kCrashed;
  }

 private:
  SimulatorParams params_;
  double dt_s_;
  int64_t k_ = 0;
  std::optional<QuadrotorSim> quad_;
  std::optional<HeadPlant> head_;
  std::vector<VehicleEvent> events_;
};

}  // namespace argus::dynamics
