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

std::optional<ClockStep> ClockStepDetector::update(int64_t wall_ns, int64_t monotonic_ns) {
  const int64_t offset = wall_ns - monotonic_ns;
  std::optional<ClockStep> step;
  if (offset_ns_) {
    const int64_t change = offset - *offset_ns_;
    if (change > tolerance_ns_ || change < -tolerance_ns_) {
      step = ClockStep{wall_ns, change};
      ++steps_;
    }
  }
  // Follow the slow drift too, so that slewing never adds up to a false step.
  offset_ns_ = offset;
  return step;
}

WallClock::Reading WallClock::now() {
  Reading r;
  r.stamp_ns = wall_clock_ns();
  r.step = detector_.update(r.stamp_ns, monotonic_ns());
  return r;
}

int64_t SteadyWallClock::at(int64_t monotonic_ns) {
  if (!offset_ns_) offset_ns_ = wall_clock_ns() - time::monotonic_ns();
  return monotonic_ns + *offset_ns_;
}

}  // namespace argus::time
