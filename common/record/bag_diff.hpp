#pragma once
// `argus bag diff A B`: compares two recordings topic by topic and message by message (the
// CDR bytes, in recorded order per topic). Times are not compared: two runs of a
// deterministic pipeline differ in when, never in what.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/core/topic_filter.hpp"

namespace argus::record {

struct TopicDiff {
  std::string topic;
  uint64_t messages_a = 0, messages_b = 0;
  /// Index (per topic, from 0) of the first message whose bytes differ, or that only one side has.
  std::optional<uint64_t> first_difference;
  uint64_t differing = 0;  ///< messages present on both sides with different bytes
  bool only_in_a = false, only_in_b = false;
  [[nodiscard]] bool identical() const {
    return !only_in_a && !only_in_b && messages_a == messages_b && !first_difference;
  }
};

struct DiffResult {
  std::vector<TopicDiff> topics;  ///< by name
  [[nodiscard]] bool identical() const;
};

/// Compares the topics `filter` selects. Throws argus::Error (usage) for an unreadable file.
[[nodiscard]] DiffResult diff_recordings(const std::string& a, const std::string& b,
                                         const TopicFilter& filter);
[[nodiscard]] std::string format_diff(const DiffResult& d, const std::string& a, const std::string& b);

}  // namespace argus::record
