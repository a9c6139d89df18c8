#pragma once
// Maps recorded time to wall time for paced playback: message t_log is due at
//   start + (t_log - t_first) / rate
// on the monotonic clock. Pure: times are arguments.

#include <cstdint>

namespace argus::replay {

class PlaybackClock {
 public:
  /// `rate` recorded seconds per wall second; `fast` = every message due at once.
  PlaybackClock(double rate, bool fast) : rate_(rate), fast_(fast) {}
  /// The first message (recorded time `log_ns`) plays at wall time `now_ns`.
  void start(uint64_t log_ns, int64_t now_ns) {
    first_log_ = log_ns;
    latest_log_ = log_ns;
    start_wall_ = now_ns;
    started_ = true;
  }
  [[nodiscard]] bool started() const { return started_; }
  /// After a pause or a step: the message recorded at `log_ns` is due at `now_ns`, and the
  /// recorded timing goes on from there.
  void rebase(uint64_t log_ns, int64_t now_ns) { start(log_ns, now_ns); }
  /// Wall time (monotonic ns) at which the message recorded at `log_ns` is due.
  [[nodiscard]] int64_t due_ns(uint64_t log_ns) const;
  /// Recorded time that goes back by more than this is a step of the recording's clock
  /// (recordings whose log times are a wall clock that was stepped), not topics interleaved.
  static constexpr uint64_t kStepBackNs = 1'000'000'000;
  /// Call with every message before due_ns: when its recorded time went back by more than
  /// kStepBackNs from the latest one, the clock rebases there (the message is due at
  /// `now_ns`, the timing goes on from it) instead of playing everything up to the old
  /// time at once; returns true then.
  bool rebase_if_stepped_back(uint64_t log_ns, int64_t now_ns);

 private:
  double rate_;
  bool fast_;
  bool started_ = false;
  uint64_t first_log_ = 0;
  uint64_t latest_log_ = 0;  ///< the latest recorded time seen since the last rebase
  int64_t start_wall_ = 0;
};

}  // namespace argus::replay
