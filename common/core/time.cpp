#include "common/core/time.hpp"

#include <cmath>
#include <ctime>

namespace argus::time {

int64_t s_to_ns(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

int64_t period_ns(double rate_hz) { return rate_hz > 0.0 ? s_to_ns(1.0 / rate_hz) : 0; }

namespace {
int64_t read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerSec + ts.tv_nsec;
}
}  // namespace

int64_t wall_clock_ns() { return read_clock(CLOCK_REALTIME); }
int64_t monotonic_ns() { return read_clock(CLOCK_MONOTONIC); }

}  // namespace argus::time
