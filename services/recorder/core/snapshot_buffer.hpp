#pragma once
// argus-record's snapshot window: the samples of the last `window` of log time, in arrival
// order, bounded in bytes as well (beyond the bound the oldest go even inside the window).
// Pure: the node adds what it takes and writes the contents when a snapshot is asked for.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace argus::recorder {

struct BufferedSample {
  std::string topic;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::vector<uint8_t> bytes;
};

class SnapshotBuffer {
 public:
  SnapshotBuffer(uint64_t window_ns, uint64_t max_bytes) : window_ns_(window_ns), max_bytes_(max_bytes) {}
  /// Adds a sample (log times non-decreasing, as the recorder takes them) and lets the oldest go.
  void add(BufferedSample s);
  [[nodiscard]] const std::deque<BufferedSample>& samples() const { return samples_; }
  [[nodiscard]] uint64_t bytes() const { return bytes_; }
  /// Samples that left the window by age, and those pushed out by the byte bound.
  [[nodiscard]] uint64_t aged_out() const { return aged_out_; }
  [[nodiscard]] uint64_t pushed_out() const { return pushed_out_; }

 private:
  uint64_t window_ns_, max_bytes_;
  std::deque<BufferedSample> samples_;
  uint64_t bytes_ = 0, aged_out_ = 0, pushed_out_ = 0;
};

}  // namespace argus::recorder
