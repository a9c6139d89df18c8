#pragma once
// Binocular head plant: pan, tilt, left and right vergence joints driven by servos with
// position and velocity control modes (seed 001 §2.2: saccades "by means of position
// control of all degrees of freedom"; §2.3: "during the pursuit process velocity control
// of the degrees of freedom is used"), and the motorised lens (zoom, focus, aperture) of
// seed 001 Table 1.
//
// Joint servo model (per joint, time step dt): the velocity follows a target velocity with
// at most max_accel·dt change per step, |velocity| ≤ max_speed, and the position integrates
// the new velocity (semi-implicit Euler). The target velocity is
//   position mode: towards the target, no faster than what still stops on it;
//   velocity mode: the commanded velocity;
// and, in both, no faster than what still stops at the joint limit ahead. "What still
// stops" is the exact discrete braking speed: braking from a velocity u = (m + f)·a·dt
// (m integer, 0 ≤ f < 1) covers D(u) = a·dt²·(m + 1)·(m/2 + f) before it reaches 0, and
// v_brake(e) = D⁻¹(e). Following it lands exactly on the target or limit. Joints therefore never pass a limit and never exceed their
// speed or acceleration limit. Commanded positions outside the limits are clamped to the
// limit (counted); commanded speeds above the limit are clamped to it (counted).
//
// Lens model (per axis): the position moves towards its target at no more than the axis
// speed; targets are clamped to the range and quantised to the axis precision of seed 001
// Table 1 (the encoder resolution: range/90000 for zoom and focus, range/50000 for
// aperture). Table 1 gives no acceleration. OCR reading of Table 1's velocity column
// "~1.2 * range/s": 1.2 full ranges per second.
//
// Focus is kept in dioptres (1/m, the inverse of the focused distance): Table 1's focus
// range [1 … ∞] m is [1 … 0] dpt, a finite interval that a motor traverses linearly at
// "1.2 · range/s" = 1.2 dpt/s. focus_distance_m() converts (0 dpt = +inf m).
//
// Ranges and speeds. TRICLOPS (seed 000): pan ±96.3°, tilt +27.5°/−65.3°, vergence ±44°,
// baseline 11 in. Seed 000 gives no joint speeds or accelerations and seed 001 gives no
// joint ranges for its MDOF head (only the lens table), so: triclops_head_params() takes
// seed 000's ranges and baseline, joint speeds/accelerations chosen (see the function),
// and seed 001 Table 1's lens.

#include <array>
#include <cstdint>
#include <limits>

#include "services/vehicle_dynamics/core/status.hpp"

namespace argus::dynamics {

enum class HeadJoint : int { kPan = 0, kTilt = 1, kLeftVergence = 2, kRightVergence = 3 };
inline constexpr int kHeadJointCount = 4;

struct JointLimits {
  double min_rad = 0.0;
  double max_rad = 0.0;
  double max_speed_rad_s = 1.0;  ///< > 0
  /// > 0; +inf = the velocity changes instantly.
  double max_accel_rad_s2 = std::numeric_limits<double>::infinity();
};

struct LensAxisParams {
  double min = 0.0;          ///< range lower end [axis unit]
  double max = 1.0;          ///< range upper end [axis unit]
  double max_speed = 1.0;    ///< [axis unit / s]
  double resolution = 0.0;   ///< target quantum [axis unit]; 0 = continuous
};

struct LensParams {
  LensAxisParams zoom_mm;            ///< focal length [mm]
  LensAxisParams focus_dioptre;      ///< 1 / focused distance [1/m]
  LensAxisParams aperture_f_number;  ///< f-number [-]
};

struct HeadParams {
  std::array<JointLimits, kHeadJointCount> joints{};  ///< indexed by HeadJoint
  double baseline_m = 0.2794;  ///< distance between the vergence axes (TRICLOPS: 11 in)
  LensParams lens;             ///< same lens model on both eyes
};

/// Throws argus::Error (usage) naming the field for a bad value.
void validate(const HeadParams& p);

/// Seed 001 Table 1: zoom [12.5, 75] mm at 1.2·range/s, precision range/90000; aperture
/// [1.2, 16] at 2.2·range/s, precision range/50000; focus [1, ∞] m = [0, 1] dpt at
/// 1.2·range/s, precision range/90000.
[[nodiscard]] LensParams mdof_lens_params();

/// TRICLOPS (seed 000): pan ±96.3°, tilt −65.3°…+27.5°, vergence ±44°, baseline 11 in
/// (0.2794 m); lens of seed 001 Table 1. Speeds and accelerations are not in the seeds and
/// were chosen: pan and tilt 180 °/s and 1000 °/s², vergence 360 °/s and 2000 °/s².
[[nodiscard]] HeadParams triclops_head_params();

enum class JointMode : int {
  kPosition = 0,  ///< value = target position [rad]
  kVelocity = 1,  ///< value = target velocity [rad/s]
};

struct JointCommand {
  JointMode mode = JointMode::kPosition;
  double value = 0.0;
};

struct LensCommand {
  double zoom_mm = 12.5;
  double focus_dioptre = 0.0;  ///< 0 = focused at infinity
  double aperture_f_number = 16.0;
};

struct HeadCommand {
  std::array<JointCommand, kHeadJointCount> joints{};
  LensCommand lens;
};

struct JointState {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  bool at_limit = false;  ///< resting on min_rad or max_rad
  friend bool operator==(const JointState&, const JointState&) = default;
};

struct LensState {
  double zoom_mm = 12.5;
  double focus_dioptre = 0.0;
  double aperture_f_number = 16.0;
  friend bool operator==(const LensState&, const LensState&) = default;
};

struct HeadState {
  std::array<JointState, kHeadJointCount> joints{};
  LensState lens;
  friend bool operator==(const HeadState&, const HeadState&) = default;
};

/// Focused distance [m] of a focus setting [dpt]; +inf for 0 dpt.
[[nodiscard]] double focus_distance_m(double focus_dioptre);
/// The focus setting [dpt] of a focused distance [m] (HeadState.focus_m): the inverse of
/// focus_distance_m, 0 dpt for +inf and for 0 (an unset field); a NaN stays NaN.
[[nodiscard]] double focus_dioptre_of_distance(double focus_m);

/// The head plant. Holds the last accepted command; step() moves the joints and lens.
class HeadPlant {
 public:
  /// Throws argus::Error (usage) for invalid parameters or an initial state outside the
  /// limits. Default initial state: joints at 0 (clamped into the range), at rest; lens at
  /// the minimum zoom, focused at infinity, aperture at its minimum f-number. The initial
  /// command holds that state.
  explicit HeadPlant(const HeadParams& params);
  HeadPlant(const HeadParams& params, const HeadState& initial);

  /// Joints and lens at once. A non-finite or invalid field rejects the whole command.
  CommandOutcome set_command(const HeadCommand& cmd);
  CommandOutcome set_joint_command(HeadJoint joint, const JointCommand& cmd);
  CommandOutcome set_lens_command(const LensCommand& cmd);

  /// Advances by dt_s [s] (finite, > 0; anything else is ignored and counted).
  void step(double dt_s);

  [[nodiscard]] const HeadState& state() const { return state_; }
  [[nodiscard]] const HeadParams& params() const { return params_; }
  [[nodiscard]] const JointState& joint(HeadJoint j) const {
    return state_.joints[static_cast<std::size_t>(j)];
  }
  [[nodiscard]] uint64_t rejected_count() const { return rejected_; }
  [[nodiscard]] uint64_t clamped_count() const { return clamped_; }
  [[nodiscard]] uint64_t invalid_dt_count() const { return invalid_dt_; }

 private:
  void step_joint(int i, double dt_s);
  JointCommand clamp_joint_command(int i, const JointCommand& c, bool* clamped) const;
  LensCommand clamp_lens_command(const LensCommand& c, bool* clamped) const;

  HeadParams params_;
  HeadState state_;
  std::array<JointCommand, kHeadJointCount> joint_cmd_{};
  LensCommand lens_cmd_;
  uint64_t rejected_ = 0;
  uint64_t clamped_ = 0;
  uint64_t invalid_dt_ = 0;
};

}  // namespace argus::dynamics
