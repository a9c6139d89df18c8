#pragma once
// `argus bag filter` and `argus bag merge`: new recordings made from recorded ones, message
// bytes, schemas, channel metadata and the files' metadata records kept. Through the typed
// reader (log-time order), so a merge interleaves its inputs as they were recorded.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/core/topic_filter.hpp"
#include "common/record/mcap_writer.hpp"

namespace argus::record {

struct EditReport {
  std::map<std::string, uint64_t> messages;  ///< written, by topic
  uint64_t first_log_ns = 0, last_log_ns = 0;
  uint64_t input_first_log_ns = 0, input_last_log_ns = 0;  ///< the input's (first input's) span
  std::vector<std::string> problems;         ///< damage skipped in the inputs, per file
  [[nodiscard]] uint64_t total() const;
};

struct FilterOptions {
  TopicFilter topics{{}, "", ""};
  /// Seconds from the recording's first message: [start, end). Unset = its start / its end.
  std::optional<double> start_s, end_s;
  Compression compression = Compression::kZstd;
};

/// Writes the messages of `in` that `o` selects to `out`. Throws argus::Error (usage) for an
/// unreadable input, an output that is the input, a range outside the recording (naming its
/// length) or a selection that matches no topic (naming those there are).
EditReport filter_recording(const std::string& in, const std::string& out, const FilterOptions& o);

/// Writes every message of `inputs` to `out` in log-time order, one channel per topic. Throws
/// argus::Error (usage) when a topic has different types or IDL in two inputs, or an input is
/// unreadable. Metadata records keep their names; a name in several inputs with different
/// values is kept once per input as "name@<file name>". The recorder's record
/// (argus.recorder) is written for the new file in both: stored.<topic> what it holds,
/// lost.<topic> what its inputs lost.
EditReport merge_recordings(const std::vector<std::string>& inputs, const std::string& out,
                            Compression compression = Compression::kZstd);

[[nodiscard]] std::string format_edit(const EditReport& r, const std::string& out);

}  // namespace argus::record
