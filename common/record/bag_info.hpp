#pragma once
// What `argus bag info` says about a recording: topics, types, counts, rates, duration, size,
// lost counts, and whether the file is complete. Reads the data section (tolerant of damage).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/record/mcap_reader.hpp"

namespace argus::record {

struct TopicInfo {
  std::string topic, type, message_encoding, schema_encoding;
  uint64_t messages = 0, bytes = 0;
  uint64_t first_log_ns = 0, last_log_ns = 0;
  int64_t lost = -1;    ///< from the recorder's metadata; -1 = not recorded
  int64_t stored = -1;  ///< the recorder's own count of what it wrote; -1 = not recorded
  [[nodiscard]] double rate_hz() const;
};

/// A step of the wall clock the recorder saw while it recorded (its metadata clock_step.<n>).
struct RecordedClockStep {
  int64_t log_ns = 0;   ///< log time of the step (log times themselves never step)
  int64_t step_ns = 0;  ///< > 0 ahead, < 0 back: stamps of REALTIME data jump by this
};

struct BagInfo {
  std::string path;
  ScanReport scan;
  std::vector<TopicInfo> topics;  ///< by topic name
  std::vector<RecordedClockStep> clock_steps;  ///< in log time order
  uint64_t first_log_ns = 0, last_log_ns = 0;
  [[nodiscard]] double duration_s() const;
};

/// Throws argus::Error (usage) if the file cannot be opened or is not MCAP.
[[nodiscard]] BagInfo bag_info(const std::string& path);
[[nodiscard]] std::string format_bag_info(const BagInfo& info);
[[nodiscard]] nlohmann::ordered_json bag_info_json(const BagInfo& info);

}  // namespace argus::record
