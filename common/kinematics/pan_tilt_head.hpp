#pragma once
// Geometry of the simulated binocular head (seed 001's MDOF head, seed 000's TRICLOPS): a pan
// joint on a fixed base, a tilt joint on it, and two eyes on the tilt bar, each turning about
// its own vertical axis (vergence). The forward map gives each eye's camera pose; the inverse
// map points the cyclopean eye at a world point with symmetric vergence (seed 001 §2.2: the
// saccade moves "neck and eyes at once", the cyclopean eye looking at the target).
//
// Frames (x forward, y left, z up unless said otherwise):
//   base B      fixed in the world: T_world_base.
//   neck N      B · Rot_z(pan) · Trans(0, 0, tilt_height) · Rot_y(−tilt)   (tilt > 0 looks up)
//   eye E_left  N · Trans(eye_forward, +b/2, 0) · Rot_z(−vergence_left)   (turns right, inwards)
//   eye E_right N · Trans(eye_forward, −b/2, 0) · Rot_z(+vergence_right)  (turns left, inwards)
//   camera C    E with the optical convention x right, y down, z forward (as world::camera_pose).
// b is the baseline between the vergence axes. Vergence angles are positive towards the other
// eye, as in idl/head.idl.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace argus::kinematics {

struct PanTiltHeadGeometry {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  double baseline_m = 0.2794;   ///< between the vergence axes (TRICLOPS: 11 in)
  double tilt_height_m = 0.0;   ///< tilt axis above the pan joint
  double eye_forward_m = 0.0;   ///< vergence axes ahead of the tilt axis
};

/// A head standing at `base_m` in the world, turned by `yaw_rad` about the world z (its x
/// forward): the one construction argus-dynamics (the plant) and argus-gaze (the tracker) use,
/// so that the same config numbers give the same head in both.
[[nodiscard]] PanTiltHeadGeometry pan_tilt_head_at(const Eigen::Vector3d& base_m, double yaw_rad, double baseline_m,
                                                   double tilt_height_m, double eye_forward_m);

struct HeadAngles {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  double vergence_left_rad = 0.0;
  double vergence_right_rad = 0.0;
};

struct EyePoses {
  Eigen::Isometry3d T_world_left_camera;   ///< optical frame
  Eigen::Isometry3d T_world_right_camera;  ///< optical frame
  Eigen::Isometry3d T_world_neck;          ///< the tilted neck frame (cyclopean eye at its origin
                                           ///< shifted by eye_forward_m)
};

/// The forward map.
[[nodiscard]] EyePoses eye_poses(const PanTiltHeadGeometry& g, const HeadAngles& q);

/// Where the cyclopean eye (midpoint of the eyes) is, in the world, for angles q.
[[nodiscard]] Eigen::Vector3d cyclopean_position(const PanTiltHeadGeometry& g, const HeadAngles& q);

/// The angles that look at `target_world` with the cyclopean eye and verge both eyes on it
/// symmetrically. Exact: after it, both optical axes pass through the target (the pan/tilt
/// solution accounts for tilt_height and eye_forward by a short fixed-point iteration).
/// False (q unchanged) for a target at the cyclopean eye or not finite.
bool look_at(const PanTiltHeadGeometry& g, const Eigen::Vector3d& target_world, HeadAngles& q);

/// The point the two optical axes come closest to (their midpoint), and the distance between
/// the axes there [m]; false for parallel or diverging axes (no fixation point in front).
bool fixation_point(const EyePoses& eyes, Eigen::Vector3d& point_world, double* gap_m = nullptr);

}  // namespace argus::kinematics
