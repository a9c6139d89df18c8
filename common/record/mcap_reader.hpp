#pragma once
// Reads MCAP files record by record, tolerant of damage: a torn end, a chunk whose CRC or
// decompression fails, a record that runs past the file. It never crashes on bad bytes; it
// hands over what is intact and says what it skipped. No DDS in here.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace argus::record {

struct SchemaRecord {
  uint16_t id = 0;
  std::string name, encoding;
  std::vector<uint8_t> data;
};

struct ChannelRecord {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  std::span<const uint8_t> data;  ///< valid during the callback only
};

struct ChunkInfo {
  uint64_t offset = 0;            ///< file offset of the chunk record
  uint64_t start_time_ns = 0, end_time_ns = 0;
  std::string compression;
  uint64_t compressed_size = 0, uncompressed_size = 0;
  uint64_t messages = 0;
};

struct ScanReport {
  bool header_ok = false;
  bool complete = false;          ///< data end, summary, footer and trailing magic present
  bool summary_crc_ok = false;    ///< footer CRC matches (when complete and CRCs were written)
  std::string library, profile;
  uint64_t messages = 0;
  std::vector<ChunkInfo> chunks;  ///< chunks read intact, in file order
  uint64_t bad_chunks = 0;        ///< chunks skipped (CRC, decompression, malformed content)
  uint64_t end_offset = 0;        ///< where the readable records end
  uint64_t file_size = 0;
  std::map<std::string, std::map<std::string, std::string>> metadata;  ///< by record name
  std::vector<std::string> problems;  ///< what was skipped and why, with offsets
};

struct ScanVisitor {
  std::function<void(const SchemaRecord&)> on_schema;
  std::function<void(const ChannelRecord&)> on_channel;
  std::function<void(const MessageView&)> on_message;
  /// Return false to stop the scan early (after the current message).
  std::function<bool()> keep_going;
  /// Skip the contents of chunks (no decompression): a quick look at the records outside them
  /// (argus writers put schemas and channels there).
  bool skip_chunks = false;
};

/// The records of one step of a scan: one chunk's records, or one record outside chunks.
/// Within a chunk, schemas and channels are listed before the messages.
struct RecordBatch {
  std::shared_ptr<const void> owner;  ///< keeps the bytes the messages point into alive
  std::vector<SchemaRecord> schemas;
  std::vector<ChannelRecord> channels;
  std::vector<MessageView> messages;  ///< data valid while `owner` (or a copy of it) is held
  uint64_t start_time_ns = 0;         ///< the chunk's declared first log time; a lone message's own
  bool chunk = false;
  void clear();
};

struct ScannerOptions {
  /// Skip the contents of chunks (no decompression): see ScanVisitor::skip_chunks. (No skipping
  /// by time: a chunk outside a range may still hold the schema and channel records that later
  /// messages need, as other writers put them there.)
  bool skip_chunks = false;
};

/// Pull-based reading of the data section, one batch at a time, in file order, with the
/// same tolerance as scan_mcap (which is built on it). Holds the file mapped while it lives;
/// the batches' owners keep their bytes alive after it is gone.
class McapScanner {
 public:
  /// Throws argus::Error (usage) when the file cannot be opened or is not MCAP at all.
  explicit McapScanner(const std::string& path, ScannerOptions options = {});
  ~McapScanner();
  McapScanner(const McapScanner&) = delete;
  McapScanner& operator=(const McapScanner&) = delete;
  /// The next batch (replacing `batch`'s contents); false when the readable records end.
  bool next(RecordBatch& batch);
  /// What was read and skipped so far; complete once next() has returned false.
  [[nodiscard]] const ScanReport& report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads `path` front to back (data section only; the summary is checked, not needed).
/// Throws argus::Error only when the file cannot be opened or is not MCAP at all.
ScanReport scan_mcap(const std::string& path, const ScanVisitor& visitor);

/// scan_mcap for readers that dispatch on the topic: each message with its channel's topic
/// (messages of a channel not yet seen are skipped, as no topic names them).
ScanReport scan_mcap_by_topic(const std::string& path,
                              const std::function<void(const std::string& topic, const MessageView&)>& on_message);

/// Rebuilds a valid, indexed MCAP at `out_path` from everything intact in `in_path` (a file
/// whose writer was killed, a truncated or damaged one). Returns the report of the scan.
ScanReport recover_mcap(const std::string& in_path, const std::string& out_path);

}  // namespace argus::record
