#include "services/uav_navigator/core/egomotion_sensors/fuzzy.hpp"

#include <cmath>
#include <string>

#include "common/core/error.hpp"

namespace argus::nav::ego {

std::string_view to_string(DistanceClass c) {
  switch (c) {
    case DistanceClass::kNear: return "near";
    case DistanceClass::kMedium: return "medium";
    case DistanceClass::kFar: return "far";
  }
  return "?";
}

void validate(const FuzzyParams& p, std::string_view name) {
  const std::string n(name);
  const bool finite = std::isfinite(p.near_full_m) && std::isfinite(p.medium_full_begin_m) &&
                      std::isfinite(p.medium_full_end_m) && std::isfinite(p.far_full_m);
  if (!finite) throw usage_error(n + ": fuzzy breakpoints must be finite");
  if (p.near_full_m < 0.0) throw usage_error(n + ".near_full_m must be >= 0");
  if (!(p.near_full_m < p.medium_full_begin_m))
    throw usage_error(n + ": need near_full_m < medium_full_begin_m");
  if (!(p.medium_full_begin_m <= p.medium_full_end_m))
    throw usage_error(n + ": need medium_full_begin_m <= medium_full_end_m");
  if (!(p.medium_full_end_m < p.far_full_m))
    throw usage_error(n + ": need medium_full_end_m < far_full_m");
}

Membership fuzzify(double d, const FuzzyParams& p) {
  Membership m;
  if (std::isnan(d)) {
    m.near = 1.0;
    return m;
  }
  if (d <= p.near_full_m) {
    m.near = 1.0;
  } else if (d < p.medium_full_begin_m) {
    m.medium = (d - p.near_full_m) / (p.medium_full_begin_m - p.near_full_m);
    m.near = 1.0 - m.medium;
  } else if (d <= p.medium_full_end_m) {
    m.medium = 1.0;
  } else if (d < p.far_full_m) {
    m.far = (d - p.medium_full_end_m) / (p.far_full_m - p.medium_full_end_m);
    m.medium = 1.0 - m.far;
  } else {
    m.far = 1.0;
  }
  return m;
}

DistanceClass defuzzify(const Membership& m) {
  // >= keeps the nearer class on a tie (safety first).
  if (m.near >= m.medium && m.near >= m.far) return DistanceClass::kNear;
  if (m.medium >= m.far) return DistanceClass::kMedium;
  return DistanceClass::kFar;
}

DistanceClass classify_distance(double distance_m, const FuzzyParams& params) {
  return defuzzify(fuzzify(distance_m, params));
}

}  // namespace argus::nav::ego
