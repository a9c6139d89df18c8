#pragma once
// Vergence of seed 001 §2.3 ("The Vergence Process") and depth by triangulation of §3.3.
//
// Angle conventions. The seed's vergence angle θ is measured from the BASELINE: its
// "Z_c = (B/2) tan θ" (OCR, eq. between (5) and (6)) only holds for θ between the baseline
// and the optical axis (θ → 90° for a far target), and eqs. (4)-(9) and (21)-(22) are
// consistent with that reading. argus measures the vergence angle v from the straight-ahead
// (parallel) direction, positive towards the other eye (common/kinematics/pan_tilt_head.hpp,
// idl/head.idl). So θ = π/2 − v, tan θ = 1/tan v, sin θ = cos v, sin 2θ = sin 2v.
//
// Image conventions: optical frame x right, y down, z forward; pixel offsets from the
// principal point; Δv_x = v_l,x − v_r,x (left minus right eye, as eq. (3)) [px/s].
// With these conventions an approaching target has Δv_x > 0 (it drifts right in the left eye
// and left in the right eye) and needs the vergence to grow, so eq. (9) keeps its printed sign
// for dv/dt: dv/dt = +Δv_x / (2 f). (The seed's own signs are loose - eq. (8) sets
// ∂Z/∂t = t_z while its V_c = −t_c makes t_z an approach speed; we reason from the geometry,
// and the tests check the signs against the head kinematics.)

#include <Eigen/Core>

#include "services/binocular_tracker/core/status.hpp"

namespace argus::gaze {

struct VergenceParams {
  /// Gain [1/s] of the position term that closes the residual horizontal fixation
  /// disparity measured by the grey-level correlation (seed 001 §2.3: "we use a grey level
  /// cross correlation to adjust vergence ... every 10th frame"). Not in the seed (it gives no
  /// gain): 2/s closes a residual in about 0.5 s, slower than the 25 Hz flow loop. >= 0.
  double position_gain_per_s = 2.0;
  /// Correlation correction every N-th frame (seed 001 §2.3: "every 10th frame"). >= 1.
  int correlation_every_n_frames = 10;
  /// |Δv_x| [px/s] below which the flow disparity is taken as "no motion in depth":
  /// time-to-contact is not computed (Status::kDegenerate). Chosen: 0.1 px/s is about the
  /// noise of a 64x64 single-motion estimate over one 40 ms frame. > 0.
  double min_flow_disparity_px_s = 0.1;
};

/// Throws argus::Error (usage) naming the field.
void validate(const VergenceParams& p);

/// seed 001 eq. (9): vergence joint rate dv/dt = Δv_x / (2 f) [rad/s], the same for both
/// eyes (symmetric vergence, positive = converging).
/// kNonFinite for a NaN/inf input; kDegenerate for focal_px <= 0.
[[nodiscard]] Scalar vergence_rate_rad_s(double flow_disparity_x_px_s, double focal_px);

/// The vergence rate command of one pursuit step: eq. (9) on the flow disparity plus the
/// correlation position term, position_gain · (atan(e_l,x/f) − atan(e_r,x/f)) / 2, where
/// e_l,x, e_r,x [px] are the horizontal offsets of the target from each image centre (pass
/// 0, 0 on the frames without a correlation measurement). Errors as vergence_rate_rad_s.
[[nodiscard]] Scalar vergence_rate_command_rad_s(double flow_disparity_x_px_s,
                                                 double left_error_x_px, double right_error_x_px,
                                                 double focal_px, const VergenceParams& params);

/// seed 001 eq. (5): time-to-contact Z_c / t_z = f sin 2θ / Δv_x = f sin 2v / Δv_x [s], v the
/// (symmetric) vergence angle [rad]. Positive: approaching; negative: receding (the time since
/// the extrapolated contact). kNonFinite; kDegenerate for focal_px <= 0, v outside (0, π/2)
/// or |Δv_x| < params.min_flow_disparity_px_s (no measurable motion in depth).
[[nodiscard]] Scalar time_to_contact_s(double flow_disparity_x_px_s, double vergence_rad,
                                       double focal_px, const VergenceParams& params);

struct VergenceAngles {
  double left_rad = 0.0;   ///< positive towards the other eye
  double right_rad = 0.0;  ///< positive towards the other eye
};

/// The vergence angles of the rays through the target rather than through the image centres:
/// the horizontal offset e_x [px] of the target in each image turns its ray by atan(e_x/f)
/// about the vergence axis (camera y = −neck z, so this is exact whatever e_y and the tilt):
///   v_l' = v_l + atan(e_l,x / f),   v_r' = v_r − atan(e_r,x / f).
/// This is how the correlation measurement "adjusts the target depth" (seed 001 §2.3).
/// kNonFinite; kDegenerate for focal_px <= 0.
[[nodiscard]] Status target_vergence(const VergenceAngles& joints, double left_error_x_px,
                                     double right_error_x_px, double focal_px,
                                     VergenceAngles* target);

struct VergenceDepth {
  /// kOk; kNonFinite; kDegenerate: baseline <= 0, an angle outside (−π/2, π/2), or parallel /
  /// diverging rays (tan v_l + tan v_r <= 1e-9: the fixation point is at or beyond infinity).
  Status status = Status::kDegenerate;
  double depth_m = 0.0;        ///< D of eq. (21): distance from the baseline [m]
  double left_range_m = 0.0;   ///< D_left of eq. (22): left lens to target [m]
  double right_range_m = 0.0;  ///< D_right of eq. (22): right lens to target [m]
  /// The fixation point in the plane of the vergence axes: x forward from the baseline
  /// midpoint (= D), y left (0 for symmetric vergence) [m].
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();
};

/// seed 001 eqs. (21)-(22), with θ = π/2 − v (see the top of this file):
///   D = b tan θ_l tan θ_r / (tan θ_l + tan θ_r) = b / (tan v_l + tan v_r)        (21)
///   D_left = D / sin θ_l = D / cos v_l,   D_right = D / cos v_r                    (22)
[[nodiscard]] VergenceDepth triangulate_vergence(double baseline_m, const VergenceAngles& v);

}  // namespace argus::gaze
