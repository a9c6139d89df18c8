#include "services/replay/core/playback_clock.hpp"

#include <cmath>

namespace argus::replay {

int64_t PlaybackClock::due_ns(uint64_t log_ns) const {
  if (fast_ || !started_) return start_wall_;
  // Messages recorded out of order (several topics) are due at once rather than in the past.
  const double rel = log_ns > first_log_ ? static_cast<double>(log_ns - first_log_) : 0.0;
  return start_wall_ + static_cast<int64_t>(std::llround(rel / rate_));
}

bool PlaybackClock::rebase_if_stepped_back(uint64_t log_ns, int64_t now_ns) {
  if (!started_) return false;
  if (log_ns + kStepBackNs < latest_log_) {
    start(log_ns, now_ns);
    return true;
  }
  if (log_ns > latest_log_) latest_log_ = log_ns;
  return false;
}

}  // namespace argus::replay
