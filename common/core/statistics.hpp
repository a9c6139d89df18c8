#pragma once
// Order statistics of samples (reports, benchmarks, probes).

#include <vector>

namespace argus {

/// The p-quantile (p in [0, 1]) of `samples` by the nearest rank on (n − 1) p: p = 0.5 the
/// median, 0.95 the 95th percentile; p outside [0, 1] is clamped. 0 for no samples or a NaN p.
[[nodiscard]] double percentile(std::vector<double> samples, double p);

}  // namespace argus
