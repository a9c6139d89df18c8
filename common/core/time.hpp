#pragma once
// Time helpers. Stamps are int64 nanoseconds (Header.stamp_ns). Core algorithms take time as
// an input; only clock sources (a camera in REALTIME mode, the simulation clock master) call
// the clock functions here.

#include <chrono>
#include <cstdint>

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

}  // namespace argus::time
