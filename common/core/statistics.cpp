#include "common/core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace argus {

double percentile(std::vector<double> samples, double p) {
  if (samples.empty() || !std::isfinite(p)) return 0.0;
  const double q = std::clamp(p, 0.0, 1.0);
  const auto k = static_cast<std::size_t>(q * static_cast<double>(samples.size() - 1) + 0.5);
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(k), samples.end());
  return samples[k];
}

}  // namespace argus
