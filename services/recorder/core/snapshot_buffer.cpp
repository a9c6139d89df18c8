#include "services/recorder/core/snapshot_buffer.hpp"

namespace argus::recorder {

void SnapshotBuffer::add(BufferedSample s) {
  const uint64_t newest = s.log_time_ns;
  bytes_ += s.bytes.size();
  samples_.push_back(std::move(s));
  while (samples_.size() > 1) {
    const BufferedSample& oldest = samples_.front();
    const bool old = newest > oldest.log_time_ns && newest - oldest.log_time_ns > window_ns_;
    const bool over = bytes_ > max_bytes_;
    if (!old && !over) break;
    (old ? aged_out_ : pushed_out_)++;
    bytes_ -= oldest.bytes.size();
    samples_.pop_front();
  }
}

}  // namespace argus::recorder
