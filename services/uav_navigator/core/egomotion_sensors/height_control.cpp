#include "services/uav_navigator/core/egomotion_sensors/height_control.hpp"

#include <algorithm>
#include <cmath>

#include "common/core/error.hpp"

namespace argus::nav::ego {

std::string_view to_string(VerticalMotion m) {
  switch (m) {
    case VerticalMotion::kUp: return "up";
    case VerticalMotion::kZero: return "zero";
    case VerticalMotion::kDown: return "down";
  }
  return "?";
}

std::string_view to_string(HeightAction a) {
  switch (a) {
    case HeightAction::kNoChange: return "no speed change";
    case HeightAction::kIncreaseRising: return "increase rising speed";
    case HeightAction::kDecreaseRising: return "decrease rising speed";
    case HeightAction::kIncreaseSinking: return "increase sinking speed";
  }
  return "?";
}

void validate(const HeightParams& p) {
  if (!(p.zero_band >= 0.0 && p.zero_band < 1.0)) throw usage_error("height.zero_band: in [0, 1)");
  if (!(p.speed_step_mps > 0.0) || !std::isfinite(p.speed_step_mps))
    throw usage_error("height.speed_step_mps must be finite and > 0");
  if (!(p.max_vertical_speed_mps > 0.0) || !std::isfinite(p.max_vertical_speed_mps))
    throw usage_error("height.max_vertical_speed_mps must be finite and > 0");
  validate(p.ground, "height.ground");
}

VerticalMotion vertical_motion(double t_up, double zero_band) {
  if (t_up > zero_band) return VerticalMotion::kUp;
  if (t_up < -zero_band) return VerticalMotion::kDown;
  return VerticalMotion::kZero;  // also NaN: no evidence of vertical motion
}

HeightAction height_action(VerticalMotion ty, DistanceClass ground) {
  using A = HeightAction;
  // seed 000 Table 4: rows t_y up / zero / down, columns near / medium / far.
  static constexpr A kTable[3][3] = {
      {A::kNoChange, A::kDecreaseRising, A::kDecreaseRising},
      {A::kIncreaseRising, A::kNoChange, A::kIncreaseSinking},
      {A::kIncreaseRising, A::kIncreaseRising, A::kNoChange},
  };
  return kTable[static_cast<int>(ty)][static_cast<int>(ground)];
}

double apply_height_action(double vz, HeightAction a, const HeightParams& p) {
  if (!std::isfinite(vz)) vz = 0.0;
  switch (a) {
    case HeightAction::kNoChange: break;
    case HeightAction::kIncreaseRising: vz += p.speed_step_mps; break;
    case HeightAction::kIncreaseSinking: vz -= p.speed_step_mps; break;
    case HeightAction::kDecreaseRising:
      if (vz > 0.0) vz = std::max(vz - p.speed_step_mps, 0.0);
      break;
  }
  return std::clamp(vz, -p.max_vertical_speed_mps, p.max_vertical_speed_mps);
}

}  // namespace argus::nav::ego
