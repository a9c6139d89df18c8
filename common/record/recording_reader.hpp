#pragma once
// The typed way to read a recording: the messages of chosen topics in log-time order, within a
// time range, each with its topic, its IDL type (parsed from the schema stored in the file, so
// an old recording reads without the IDL of the build that made it) and its CDR bytes, which
// stay valid for as long as the message (or a copy of its owner) is held. Damage is tolerated
// as by scan_mcap: intact chunks are read and what was skipped is reported.
//
// Log-time order: messages are merged across chunks, holding at most the chunks whose declared
// time ranges overlap. Exact when chunks start in non-decreasing time in file order (argus'
// recorder writes them so, as do the MCAP writers we know of); otherwise, file order where they
// do not.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <queue>
#include <span>
#include <string>
#include <vector>

#include "common/core/topic_filter.hpp"
#include "common/idl/idl_types.hpp"
#include "common/record/mcap_reader.hpp"

namespace argus::record {

struct RecordedTopic {
  uint16_t channel_id = 0;
  std::string topic;
  std::string type;              ///< the DDS type name ("argus::msg::Image")
  std::string message_encoding;  ///< "cdr" for everything argus records
  idl::TypePtr model;            ///< from the stored omgidl schema; null when there is none usable
  std::string schema_problem;    ///< why `model` is null (empty when it is not)
  std::map<std::string, std::string> channel_metadata;
  std::optional<SchemaRecord> schema;  ///< as stored (to copy it into another file)
};

struct RecordedMessage {
  std::shared_ptr<const RecordedTopic> topic;  ///< shared with the reader: valid after it is gone
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  std::span<const uint8_t> data;         ///< CDR bytes, encapsulation header included
  std::shared_ptr<const void> owner;     ///< keeps `data` alive
};

struct ReadOptions {
  TopicFilter topics{{}, "", ""};        ///< default: every topic
  uint64_t start_ns = 0;                 ///< log times in [start, end)
  uint64_t end_ns = UINT64_MAX;
  bool models = true;                    ///< parse the stored schemas (false: bytes only, e.g. replay)
  /// false: file order, as written (a player that must keep a recording whose log times step
  /// back as it is, and paces across the step).
  bool log_time_order = true;
};

class RecordingReader {
 public:
  /// Throws argus::Error (usage) when the file cannot be opened or is not MCAP.
  explicit RecordingReader(const std::string& path, ReadOptions options = {});
  /// The next message in log-time order; false at the end of the readable messages.
  bool next(RecordedMessage& out);
  /// What was read and skipped so far (complete after next() returned false).
  [[nodiscard]] const ScanReport& report() const { return scanner_.report(); }
  /// Topics seen so far, by channel id (all of them once the reading is done).
  [[nodiscard]] const std::map<uint16_t, std::shared_ptr<RecordedTopic>>& topics() const { return topics_; }

 private:
  struct Pending {
    uint64_t key_ns;  // the log time, or 0 in file order
    uint64_t order;   // file order: ties keep it
    uint64_t log_time_ns;
    std::shared_ptr<const RecordedTopic> topic;
    MessageView message;
    std::shared_ptr<const void> owner;
    bool operator>(const Pending& o) const {
      return key_ns != o.key_ns ? key_ns > o.key_ns : order > o.order;
    }
  };
  bool pull();  // one more batch into the heap; false at the end
  void add_channel(const ChannelRecord& c);

  ReadOptions options_;
  McapScanner scanner_;
  RecordBatch batch_;
  bool exhausted_ = false;
  uint64_t last_batch_start_ns_ = 0;
  uint64_t order_ = 0;
  std::map<uint16_t, SchemaRecord> schemas_;
  std::map<uint16_t, std::shared_ptr<RecordedTopic>> topics_;
  std::map<uint16_t, bool> selected_;
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> heap_;
};

/// Several recordings as one: each read by a RecordingReader of its own (same options), the
/// earliest of their next messages first (ties: the earlier input). `argus bag merge` and
/// `argus-play A B ...` read with it.
class MergedReader {
 public:
  /// Throws argus::Error (usage) when a file cannot be opened or is not MCAP.
  MergedReader(const std::vector<std::string>& paths, const ReadOptions& options = {});
  /// The next message; `input` (if given) is the index of the file it comes from.
  bool next(RecordedMessage& out, size_t* input = nullptr);
  [[nodiscard]] size_t size() const { return readers_.size(); }
  [[nodiscard]] const RecordingReader& reader(size_t i) const { return *readers_[i]; }

 private:
  std::vector<std::unique_ptr<RecordingReader>> readers_;
  std::vector<RecordedMessage> head_;
  std::vector<bool> live_;
};

}  // namespace argus::record
