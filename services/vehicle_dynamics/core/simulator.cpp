#include "services/vehicle_dynamics/core/simulator.hpp"

#include <utility>

#include "common/core/error.hpp"
#include "common/core/time.hpp"

namespace argus::dynamics {

Simulator::Simulator(const SimulatorParams& params, std::shared_ptr<const CollisionWorld> world)
    : params_(params), dt_s_(time::ns_to_s(params.dt_ns)) {
  if (params_.dt_ns <= 0) throw usage_error("SimulatorParams.dt_ns: must be > 0");
  if (params_.start_stamp_ns < 0) throw usage_error("SimulatorParams.start_stamp_ns: must be >= 0");
  if (params_.quadrotor) quad_.emplace(*params_.quadrotor, std::move(world));
  if (params_.head) {
    if (params_.head_initial) head_.emplace(*params_.head, *params_.head_initial);
    else head_.emplace(*params_.head);
  }
}

CommandOutcome Simulator::set_nav_command(const NavCommand& cmd) {
  if (!quad_) return CommandOutcome::kNoSuchPlant;
  return quad_->set_command(cmd);
}

CommandOutcome Simulator::set_head_command(const HeadCommand& cmd) {
  if (!head_) return CommandOutcome::kNoSuchPlant;
  return head_->set_command(cmd);
}

void Simulator::step() {
  const int64_t next = k_ + 1;
  const int64_t next_stamp = params_.start_stamp_ns + next * params_.dt_ns;
  if (quad_) {
    if (auto e = quad_->step(dt_s_, next, next_stamp)) events_.push_back(std::move(*e));
  }
  if (head_) head_->step(dt_s_);
  k_ = next;
}

}  // namespace argus::dynamics
