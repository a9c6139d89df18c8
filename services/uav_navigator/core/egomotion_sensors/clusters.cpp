#include "services/uav_navigator/core/egomotion_sensors/clusters.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/core/error.hpp"

namespace argus::nav::ego {

void validate(const ClusterParams& p, std::string_view name) {
  const std::string n(name);
  if (p.min_points < 1) throw usage_error(n + ".min_points must be >= 1");
  if (!(p.radius_m > 0.0) || !std::isfinite(p.radius_m))
    throw usage_error(n + ".radius_m must be finite and > 0");
  if (!(p.radius_fraction >= 0.0) || !std::isfinite(p.radius_fraction))
    throw usage_error(n + ".radius_fraction must be finite and >= 0");
}

std::vector<DepthCluster> depth_clusters(std::span<const double> distances_m,
                                         const ClusterParams& params) {
  std::vector<double> d;
  d.reserve(distances_m.size());
  for (const double x : distances_m) {
    if (std::isfinite(x)) d.push_back(x);
  }
  std::sort(d.begin(), d.end());
  std::vector<DepthCluster> out;
  std::size_t i = 0;
  while (i < d.size()) {
    const double limit = d[i] + params.radius_m + params.radius_fraction * std::abs(d[i]);
    std::size_t j = i;
    while (j + 1 < d.size() && d[j + 1] <= limit) ++j;
    const std::size_t count = j - i + 1;
    if (count < params.min_points) {
      ++i;  // d[i] belongs to no cluster
      continue;
    }
    DepthCluster c;
    double sum = 0.0;
    for (std::size_t k = i; k <= j; ++k) sum += d[k];
    c.mean_m = sum / static_cast<double>(count);
    c.min_m = d[i];
    c.max_m = d[j];
    c.count = count;
    out.push_back(c);
    i = j + 1;
  }
  return out;
}

}  // namespace argus::nav::ego
