#pragma once
// Message rate over a sliding window of arrivals, as `argus topic hz` prints it. Pure: the
// caller passes the arrival times.

#include <cstddef>
#include <cstdint>
#include <deque>

namespace argus::introspect {

struct RateStats {
  size_t samples = 0;           ///< arrivals in the window
  double rate_hz = 0;           ///< (samples - 1) / window span
  double min_interval_s = 0;
  double max_interval_s = 0;
  double stddev_interval_s = 0;
  double bytes_per_s = 0;
};

class RateMeter {
 public:
  /// Keeps the last `window` arrivals.
  explicit RateMeter(size_t window = 100) : window_(window < 2 ? 2 : window) {}
  void add(int64_t arrival_ns, size_t bytes);
  [[nodiscard]] RateStats stats() const;
  [[nodiscard]] uint64_t total() const { return total_; }

 private:
  struct Arrival {
    int64_t t_ns;
    size_t bytes;
  };
  size_t window_;
  std::deque<Arrival> arrivals_;
  uint64_t total_ = 0;
};

}  // namespace argus::introspect
