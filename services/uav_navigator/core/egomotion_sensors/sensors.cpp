#include "services/uav_navigator/core/egomotion_sensors/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/core/error.hpp"

namespace argus::nav::ego {

std::string_view to_string(SensorId s) {
  switch (s) {
    case SensorId::kFarLeft: return "far left";
    case SensorId::kLeft: return "left";
    case SensorId::kFront: return "front";
    case SensorId::kRight: return "right";
    case SensorId::kFarRight: return "far right";
  }
  return "?";
}

namespace {

void validate_sector(const Sector& s, const std::string& name) {
  if (!std::isfinite(s.azimuth_rad) || !std::isfinite(s.half_width_rad) ||
      !std::isfinite(s.min_elevation_rad) || !std::isfinite(s.max_elevation_rad))
    throw usage_error(name + ": non-finite sector angle");
  if (!(s.half_width_rad > 0.0)) throw usage_error(name + ".half_width_rad must be > 0");
  if (!(s.min_elevation_rad < s.max_elevation_rad))
    throw usage_error(name + ": min_elevation_rad must be < max_elevation_rad");
}

}  // namespace

void validate(const SensorGeometry& g) {
  for (int i = 0; i < kSensorCount; ++i) {
    validate_sector(g.horizontal[static_cast<std::size_t>(i)],
                    "geometry.horizontal[" + std::to_string(i) + "]");
  }
  for (int i = 1; i < kSensorCount; ++i) {
    if (!(g.horizontal[static_cast<std::size_t>(i - 1)].azimuth_rad <
          g.horizontal[static_cast<std::size_t>(i)].azimuth_rad))
      throw usage_error("geometry.horizontal: azimuths must increase from far left to far right");
  }
  validate_sector(g.down, "geometry.down");
  if (!(g.max_heading_offset_rad >= 0.0) || !std::isfinite(g.max_heading_offset_rad))
    throw usage_error("geometry.max_heading_offset_rad must be finite and >= 0");
}

Eigen::Matrix3d level_from_camera(double pitch_down_rad) {
  // The optical axis (0,0,1) of a camera pitched down by θ is (0, sin θ, cos θ) in the level
  // frame (y down): a rotation about x.
  const double c = std::cos(pitch_down_rad);
  const double s = std::sin(pitch_down_rad);
  Eigen::Matrix3d R;
  R << 1.0, 0.0, 0.0,  //
      0.0, c, s,       //
      0.0, -s, c;
  return R;
}

AzimuthElevation azimuth_elevation(const Eigen::Vector3d& r) {
  return {std::atan2(r.x(), r.z()), std::atan2(-r.y(), std::hypot(r.x(), r.z()))};
}

bool in_sector(const AzimuthElevation& ae, const Sector& s, double azimuth_offset_rad) {
  return std::abs(ae.azimuth_rad - (s.azimuth_rad + azimuth_offset_rad)) <= s.half_width_rad &&
         ae.elevation_rad >= s.min_elevation_rad && ae.elevation_rad <= s.max_elevation_rad;
}

double heading_azimuth_rad(const Eigen::Vector3d& t_level, bool observable,
                           const SensorGeometry& g) {
  if (!g.centre_on_heading || !observable || !t_level.allFinite() || !(t_level.z() > 0.0))
    return 0.0;
  const double az = std::atan2(t_level.x(), t_level.z());
  return std::clamp(az, -g.max_heading_offset_rad, g.max_heading_offset_rad);
}

SensorReading read_sensor(const Sector& sector_abs, std::span<const AzimuthElevation> rays,
                          std::span<const double> distance_m,
                          std::span<const AzimuthElevation> dynamic_rays,
                          const ClusterParams& cluster_params, const EncodingParams& enc) {
  SensorReading r;
  r.sector = sector_abs;
  std::vector<double> in;
  const std::size_t n = std::min(rays.size(), distance_m.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(distance_m[i]) && in_sector(rays[i], sector_abs, 0.0))
      in.push_back(distance_m[i]);
  }
  r.points = in.size();
  for (const auto& ae : dynamic_rays) {
    if (in_sector(ae, sector_abs, 0.0)) ++r.dynamic_points;
  }
  const std::vector<DepthCluster> clusters = depth_clusters(in, cluster_params);
  r.clusters = clusters.size();
  if (!clusters.empty()) {
    r.has_cluster = true;
    r.distance_m = clusters.front().mean_m;  // seed: the nearest cluster, its mean distance
    r.cluster_points = clusters.front().count;
    r.membership = fuzzify(r.distance_m, enc.fuzzy);
    r.distance_class = defuzzify(r.membership);
  } else {
    r.class_from_empty = true;
    r.distance_class = enc.empty_class;
    r.membership = Membership{};
    if (enc.empty_class == DistanceClass::kNear) r.membership.near = 1.0;
    if (enc.empty_class == DistanceClass::kMedium) r.membership.medium = 1.0;
    if (enc.empty_class == DistanceClass::kFar) r.membership.far = 1.0;
  }
  if (enc.dynamic_points_for_medium > 0 && r.dynamic_points >= enc.dynamic_points_for_medium &&
      r.distance_class == DistanceClass::kFar) {
    r.distance_class = DistanceClass::kMedium;
    r.class_capped_by_dynamic = true;
  }
  if (enc.dynamic_points_for_near > 0 && r.dynamic_points >= enc.dynamic_points_for_near) {
    r.distance_class = DistanceClass::kNear;
    r.class_near_by_dynamic = true;
  }
  return r;
}

double height_above_point_m(const Eigen::Vector3d& ray_level, double range_m) {
  return range_m * ray_level.normalized().y();
}

}  // namespace argus::nav::ego
