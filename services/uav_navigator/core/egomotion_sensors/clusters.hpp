#pragma once
// Depth clusters of one directional distance sensor (seed 000 §6.2): "each cluster K is a
// subset with at least s scene points whose distances to the cluster center are below ε";
// points may belong to no cluster; the sensor's distance D is the average distance of the
// points of the nearest cluster.
//
// The seed gives the criterion, not the algorithm. Ours, deterministic and O(n log n): sort
// the finite distances; from the smallest unassigned distance d_i take the run of all
// distances in [d_i, d_i + ε(d_i)]; if the run has at least s points it is a cluster (its
// mean lies inside the run, so every member is within ε of the centre, as the seed asks) and
// the scan goes on after it; otherwise d_i belongs to no cluster and the scan goes on at
// d_i+1. Clusters come out nearest first.
//
// ε grows with distance: ε(d) = radius_m + radius_fraction·d. Why: the depth of eq. (20) comes
// from a flow whose size falls as 1/Z, so its error grows about as Z²; a fixed ε would split
// far obstacles into noise or merge near ones. radius_fraction = 0 is the seed's fixed ε.

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace argus::nav::ego {

struct ClusterParams {
  std::size_t min_points = 3;    ///< s of the seed, >= 1
  double radius_m = 0.5;         ///< ε at zero distance [m], > 0
  double radius_fraction = 0.1;  ///< growth of ε per metre of distance [-], >= 0
};

struct DepthCluster {
  double mean_m = 0.0;  ///< D: average distance of the members [m]
  double min_m = 0.0;
  double max_m = 0.0;
  std::size_t count = 0;
};

/// Throws argus::Error (usage) when a field is out of range.
void validate(const ClusterParams& params, std::string_view name);

/// Clusters of `distances_m` (any order; NaN and inf values are ignored), nearest first.
[[nodiscard]] std::vector<DepthCluster> depth_clusters(std::span<const double> distances_m,
                                                       const ClusterParams& params);

}  // namespace argus::nav::ego
