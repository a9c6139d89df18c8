#pragma once
// Time helpers. Stamps are int64 nanoseconds (Header.stamp_ns). Core algorithms take time as
// an input; only clock sources (a camera in REALTIME mode, the simulation clock master) call
// the clock functions here.

#include <chrono>
#include <cstdint>
#include <optional>

namespace argus::time {

inline constexpr int64_t kNsPerSec = 1'000'000'000;
inline constexpr int64_t kNsPerMs = 1'000'000;

[[nodiscard]] constexpr double ns_to_s(int64_t ns) { return static_cast<double>(ns) * 1e-9; }
[[nodiscard]] constexpr double ns_to_ms(int64_t ns) { return static_cast<double>(ns) * 1e-6; }
/// Rounds to the nearest nanosecond.
[[nodiscard]] int64_t s_to_ns(double seconds);
/// Period of a rate [Hz] in ns; 0 for a rate <= 0 ("as fast as possible").
[[nodiscard]] int64_t period_ns(double rate_hz);

/// Wall clock, ns since the Unix epoch (CLOCK_REALTIME): the stamp of REALTIME mode.
[[nodiscard]] int64_t wall_clock_ns();
/// Monotonic clock, ns (CLOCK_MONOTONIC): for durations and pacing, and for latency
/// measurements between processes of one host (the clock is system-wide).
[[nodiscard]] int64_t monotonic_ns();

/// A step of the wall clock: between two readings it advanced by `step_ns` more (or, when
/// negative, less) than the monotonic clock. NTP stepping the time, `date -s`, a VM resumed.
struct ClockStep {
  int64_t wall_ns = 0;  ///< the wall clock reading after the step
  int64_t step_ns = 0;  ///< > 0: the wall clock jumped ahead; < 0: it went back
};

/// Watches pairs of (wall, monotonic) readings for steps of the wall clock. The offset
/// wall - monotonic only drifts while NTP slews (at most 500 ppm: 0.5 ms per second between
/// readings) or by a preemption between the two reads; a change beyond the tolerance is a
/// step. Pure: the readings are its input.
class ClockStepDetector {
 public:
  static constexpr int64_t kDefaultToleranceNs = 100 * kNsPerMs;
  explicit ClockStepDetector(int64_t tolerance_ns = kDefaultToleranceNs) : tolerance_ns_(tolerance_ns) {}
  /// The step since the previous reading, if any; the first reading only sets the offset.
  [[nodiscard]] std::optional<ClockStep> update(int64_t wall_ns, int64_t monotonic_ns);
  [[nodiscard]] uint64_t steps() const { return steps_; }

 private:
  int64_t tolerance_ns_;
  std::optional<int64_t> offset_ns_;  ///< wall - monotonic at the last reading
  uint64_t steps_ = 0;
};

/// The clock of REALTIME stamps: the wall clock (so that processes and hosts agree, and a
/// stamp reads as a date), watched for steps so that its user can flag them. Stamps follow a
/// step, as every other wall-clock reader on the host does; the step is reported, not hidden.
/// One instance per thread of use (not synchronised).
class WallClock {
 public:
  struct Reading {
    int64_t stamp_ns = 0;
    std::optional<ClockStep> step;  ///< set on the first reading after a step
  };
  [[nodiscard]] Reading now();
  [[nodiscard]] uint64_t steps() const { return detector_.steps(); }

 private:
  ClockStepDetector detector_;
};

/// Log times that never step: the wall clock at the first reading plus the monotonic time
/// since. A recording's time axis (pacing of a replay, rates, durations) stays true when the
/// wall clock is stepped while it records.
class SteadyWallClock {
 public:
  /// `monotonic_ns` in the monotonic clock's time base (e.g. a sample's take time).
  [[nodiscard]] int64_t at(int64_t monotonic_ns);

 private:
  std::optional<int64_t> offset_ns_;  ///< wall - monotonic at the first reading
};

}  // namespace argus::time
