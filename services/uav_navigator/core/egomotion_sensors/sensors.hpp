#pragma once
// The directional distance sensors of seed 000 §6.2-6.3: five virtual sensors "located
// symmetrically around the estimated heading direction" (far left, left, front, right, far
// right; Fig. 3) plus one looking downwards for the height control (Table 4).
//
// A sensor is "specified by a direction d and an opening angle that defines a viewing cone";
// all scene points inside the cone are its depth measurements. The seed does not give the
// angles. Here a sector is a viewing cone of rectangular cross-section, given by an azimuth
// centre and half-width and an elevation band (configurable; a band is what keeps the ground
// out of the horizontal sensors and in the downward one). By default the five horizontal
// sectors divide a 60° field of view symmetrically into five 12° slices (seed: "a symmetric
// division of the visual field").
//
// Frames. Camera frame as OpenCV and as the seed's "global coordinate system": x right, y
// down, z along the optical axis. The *level* frame is the camera frame turned about its x
// axis by the camera's mounting pitch, so that z is horizontal-forward in the body and y
// points down along body -z. The vehicle's own roll and pitch (a few degrees at the seed's
// speeds) are not compensated. Azimuth [rad] = atan2(x, z), positive to the right;
// elevation [rad] = atan2(-y, hypot(x, z)), positive up.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "services/uav_navigator/core/egomotion_sensors/clusters.hpp"
#include "services/uav_navigator/core/egomotion_sensors/fuzzy.hpp"

namespace argus::nav::ego {

/// The five horizontal sensors, left to right (seed 000 Fig. 3, Table 3 row order).
enum class SensorId : uint8_t { kFarLeft = 0, kLeft = 1, kFront = 2, kRight = 3, kFarRight = 4 };
inline constexpr int kSensorCount = 5;
[[nodiscard]] std::string_view to_string(SensorId s);

/// A viewing cone of rectangular cross-section in the level frame [rad].
struct Sector {
  double azimuth_rad = 0.0;     ///< centre, positive right
  double half_width_rad = 0.1;  ///< azimuth half-width, > 0
  double min_elevation_rad = -0.1;
  double max_elevation_rad = 0.1;
};

struct SensorGeometry {
  /// Horizontal sensors, far left .. far right; azimuth relative to the heading direction.
  std::array<Sector, kSensorCount> horizontal = {{
      {-0.41887902047863906, 0.10471975511965977, -0.10471975511965977, 0.20943951023931953},
      {-0.20943951023931953, 0.10471975511965977, -0.10471975511965977, 0.20943951023931953},
      {0.0, 0.10471975511965977, -0.10471975511965977, 0.20943951023931953},
      {0.20943951023931953, 0.10471975511965977, -0.10471975511965977, 0.20943951023931953},
      {0.41887902047863906, 0.10471975511965977, -0.10471975511965977, 0.20943951023931953},
  }};  // centres at 0, ±12°, ±24°, half-width 6°, elevation -6°..+12°
  /// The downward sensor: the lower part of the forward view (azimuth absolute, not
  /// following the heading): everything from 12° below the level horizon down, ±10° in
  /// azimuth. Was ±30°: in closed loop 1.5 m from a wall (OBSTACLE_COURSE), the wall below
  /// the camera fell in the ±30° cone, its points (nearer than the ground) made the nearest
  /// height cluster read 1.1 m at every altitude, and Table 4 climbed to 5 m (measured). At
  /// ±10° a wall 1.5 m to the side is 8.5 m ahead, above the -12° band at 1.5 m altitude.
  Sector down = {0.0, 0.17453292519943295, -1.5707963267948966, -0.20943951023931953};
  /// Centre the horizontal sensors on the estimated heading (azimuth of t), as the seed
  /// does; false: on the optical axis.
  bool centre_on_heading = true;
  /// The heading offset is clamped to ± this [rad], so that the sectors stay in view.
  double max_heading_offset_rad = 0.20943951023931953;  // 12°
};

/// Throws argus::Error (usage) for a sector with a non-positive width, an empty elevation
/// band, or a non-finite value.
void validate(const SensorGeometry& geometry);

struct AzimuthElevation {
  double azimuth_rad = 0.0;
  double elevation_rad = 0.0;
};

/// Rotation level <- camera for a camera pitched down by `pitch_down_rad` about its x axis.
[[nodiscard]] Eigen::Matrix3d level_from_camera(double pitch_down_rad);

[[nodiscard]] AzimuthElevation azimuth_elevation(const Eigen::Vector3d& ray_level);

/// True when the direction lies inside `sector` shifted by `azimuth_offset_rad`.
[[nodiscard]] bool in_sector(const AzimuthElevation& ae, const Sector& sector,
                             double azimuth_offset_rad);

/// Azimuth of the estimated heading [rad] (level-frame translation direction), clamped to
/// ±max_heading_offset_rad; 0 when not observable, not wanted, or pointing backwards.
[[nodiscard]] double heading_azimuth_rad(const Eigen::Vector3d& t_level, bool observable,
                                         const SensorGeometry& geometry);

/// What one sensor perceived.
struct SensorReading {
  Sector sector;                     ///< absolute (heading offset applied)
  std::size_t points = 0;            ///< static points with a finite distance in the sector
  std::size_t dynamic_points = 0;    ///< dynamic points (seed 000 §4) in the sector
  std::size_t clusters = 0;          ///< depth clusters found
  bool has_cluster = false;          ///< a nearest cluster exists
  double distance_m = std::numeric_limits<double>::infinity();  ///< D of the nearest cluster
  std::size_t cluster_points = 0;    ///< members of the nearest cluster
  Membership membership;             ///< fuzzy encoding of distance_m
  DistanceClass distance_class = DistanceClass::kMedium;
  bool class_from_empty = false;     ///< no cluster: the class is the configured default
  bool class_capped_by_dynamic = false;  ///< far lowered to medium by dynamic points
  bool class_near_by_dynamic = false;    ///< made near by dynamic_points_for_near
};

/// How the class of a reading is encoded (seed 000 §6.2 plus two rules the seed leaves open).
struct EncodingParams {
  FuzzyParams fuzzy;
  /// Class of a sensor that found no cluster. The seed does not say; an empty sector may be
  /// open space or an untextured wall, so the default is the cautious "acceptable".
  DistanceClass empty_class = DistanceClass::kMedium;
  /// At least this many dynamic points in a sector cap its class at medium (an independently
  /// moving object has no reliable depth from eq. (20) but is an obstacle); 0 disables.
  std::size_t dynamic_points_for_medium = 3;
  /// At least this many dynamic points make the sector near whatever its static depth: an
  /// independently moving object that covers that much of the sector is close or coming
  /// closer, and eq. (20) gives it no range (departure; the seed does not say how dynamic
  /// points enter the sensors). 0 disables.
  std::size_t dynamic_points_for_near = 8;
};

/// Fills one sensor: the points whose ray (level frame) lies in `sector_abs`, their distances
/// (`distance_m[i]` for ray i; NaN = no depth), their clusters, the nearest cluster's D, and
/// the fuzzy class. `dynamic_rays_level` are only counted.
[[nodiscard]] SensorReading read_sensor(const Sector& sector_abs,
                                        std::span<const AzimuthElevation> rays,
                                        std::span<const double> distance_m,
                                        std::span<const AzimuthElevation> dynamic_rays,
                                        const ClusterParams& clusters,
                                        const EncodingParams& encoding);

/// The horizontal sensors use the range along the ray [m] (seed: "its distance to the
/// camera"). The downward sensor uses the height of the camera above the point, range ·
/// (ray · down) [m], so that ground points measure the height above ground.
[[nodiscard]] double height_above_point_m(const Eigen::Vector3d& ray_level, double range_m);

}  // namespace argus::nav::ego
