#include "common/introspect/rate_meter.hpp"

#include <algorithm>
#include <cmath>

namespace argus::introspect {

void RateMeter::add(int64_t arrival_ns, size_t bytes) {
  arrivals_.push_back({arrival_ns, bytes});
  while (arrivals_.size() > window_) arrivals_.pop_front();
  ++total_;
}

RateStats RateMeter::stats() const {
  RateStats s;
  s.samples = arrivals_.size();
  if (arrivals_.size() < 2) return s;
  const double span = static_cast<double>(arrivals_.back().t_ns - arrivals_.front().t_ns) * 1e-9;
  double sum = 0, sum2 = 0, lo = 1e300, hi = 0;
  size_t bytes = 0;
  for (size_t i = 1; i < arrivals_.size(); ++i) {
    const double dt = static_cast<double>(arrivals_[i].t_ns - arrivals_[i - 1].t_ns) * 1e-9;
    sum += dt;
    sum2 += dt * dt;
    lo = std::min(lo, dt);
    hi = std::max(hi, dt);
    bytes += arrivals_[i].bytes;
  }
  const double n = static_cast<double>(arrivals_.size() - 1);
  s.rate_hz = span > 0 ? n / span : 0;
  s.min_interval_s = lo;
  s.max_interval_s = hi;
  const double mean = sum / n;
  s.stddev_interval_s = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  s.bytes_per_s = span > 0 ? static_cast<double>(bytes) / span : 0;
  return s;
}

}  // namespace argus::introspect
