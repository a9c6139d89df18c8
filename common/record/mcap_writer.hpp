#pragma once
// Writes MCAP files: chunked (optionally zstd or lz4), a message index per chunk, CRCs, and a
// summary section (schemas, channels, statistics, chunk and metadata indexes, summary
// offsets). Schemas and channels go into the data section as they are added, so that every
// complete chunk can be recovered from a file whose writer was killed. No DDS in here.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "common/record/mcap_format.hpp"

namespace argus::record {

enum class Compression { kNone, kZstd, kLz4 };

/// "none", "zstd", "lz4" -> Compression; throws a usage error otherwise.
[[nodiscard]] Compression parse_compression(const std::string& name);

struct WriterOptions {
  std::string profile;                 ///< MCAP header profile ("" = none)
  std::string library = "argus";
  Compression compression = Compression::kZstd;
  size_t chunk_size = 4 << 20;         ///< close a chunk when its records exceed this [bytes]
  bool crc = true;                     ///< chunk, data-section and summary CRCs
};

struct WriterStats {
  uint64_t messages = 0;
  uint64_t chunks = 0;
  uint64_t bytes_written = 0;          ///< file size so far
  uint64_t message_bytes = 0;          ///< payload bytes of all messages
};

class McapWriter {
 public:
  /// Creates (truncates) `path` and writes magic and header. Throws argus::Error (runtime)
  /// saying why the file cannot be written.
  McapWriter(const std::string& path, WriterOptions options);
  /// Closes the file properly if close() was not called (errors are swallowed here).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      std::span<const uint8_t> data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  /// Appends a message to the open chunk (closing it first if it is full). Throws on I/O
  /// errors (disk full): the file holds every chunk written before.
  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
             uint64_t publish_time_ns, std::span<const uint8_t> data);
  /// A metadata record (written to the data section at once).
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& values);
  /// Writes the open chunk to the file now (the recorder calls it at least every 500 ms).
  void flush_chunk();
  /// Open chunk's records in bytes (0 = nothing pending).
  [[nodiscard]] size_t pending_bytes() const { return chunk_.size(); }
  /// Finishes the file: last chunk, data end, summary, footer, magic.
  void close();
  [[nodiscard]] const WriterStats& stats() const { return stats_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  struct ChannelInfo {
    uint16_t schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  struct SchemaInfo {
    std::string name, encoding;
    std::vector<uint8_t> data;
  };
  struct ChunkIndexEntry {
    uint64_t start_time, end_time, offset, length;
    std::map<uint16_t, uint64_t> index_offsets;
    uint64_t index_length, compressed_size, uncompressed_size;
  };
  struct MetadataIndexEntry {
    uint64_t offset, length;
    std::string name;
  };

  void emit(std::span<const uint8_t> bytes);  // to the file, counted in the CRC
  void write_schema_record(Buffer& b, uint16_t id, const SchemaInfo& s) const;
  void write_channel_record(Buffer& b, uint16_t id, const ChannelInfo& c) const;

  std::string path_;
  WriterOptions options_;
  int fd_ = -1;
  bool closed_ = false;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::map<uint16_t, SchemaInfo> schemas_;
  std::map<uint16_t, ChannelInfo> channels_;
  std::map<uint16_t, uint64_t> channel_counts_;
  Buffer chunk_;                                                  // records of the open chunk
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  // ch -> (t, off)
  uint64_t chunk_start_ = UINT64_MAX, chunk_end_ = 0;
  uint64_t first_time_ = UINT64_MAX, last_time_ = 0;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  std::vector<MetadataIndexEntry> metadata_indexes_;
  std::vector<uint8_t> compressed_;  // reused compression buffer
  WriterStats stats_;
};

}  // namespace argus::record
