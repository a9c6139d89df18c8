#pragma once
// The MCAP container format (https://mcap.dev/spec), version 0: magic, opcodes and the
// little-endian primitives records are made of. Shared by the writer, the reader and recover.

#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace argus::record {

inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// CRC-32 (IEEE 802.3, as zlib computes it) continued from `crc`.
[[nodiscard]] uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc = 0);

/// Appends little-endian primitives to a byte buffer.
class Buffer {
 public:
  void u8(uint8_t v) { bytes_.push_back(v); }
  void u16(uint16_t v) { put(v); }
  void u32(uint32_t v) { put(v); }
  void u64(uint64_t v) { put(v); }
  void raw(std::span<const uint8_t> b) {
    // resize + memcpy, not insert: GCC 12 at -O3 takes vector::insert of the 8 magic bytes
    // for an overflow (-Wstringop-overflow, a false positive) and a Release build fails.
    if (b.empty()) return;
    const size_t at = bytes_.size();
    bytes_.resize(at + b.size());
    std::memcpy(bytes_.data() + at, b.data(), b.size());
  }
  /// uint32 length + UTF-8 bytes
  void str(std::string_view s);
  /// uint32 length + bytes
  void bytes32(std::span<const uint8_t> b);
  /// uint32 byte length + (string, string) entries, in key order
  void string_map(const std::map<std::string, std::string>& m);
  /// Starts a record: opcode and a length placeholder; end_record() fills the length in.
  size_t begin_record(Opcode op);
  void end_record(size_t start);
  [[nodiscard]] const std::vector<uint8_t>& data() const { return bytes_; }
  [[nodiscard]] std::vector<uint8_t>& data() { return bytes_; }
  [[nodiscard]] size_t size() const { return bytes_.size(); }
  void clear() { bytes_.clear(); }

 private:
  template <typename T>
  void put(T v) {
    for (size_t i = 0; i < sizeof(T); ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> bytes_;
};

/// Reads little-endian primitives from a byte range; every read is bounds-checked and a
/// short range throws argus::Error (runtime) naming what was being read.
class Cursor {
 public:
  explicit Cursor(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  uint8_t u8();
  uint16_t u16();
  uint32_t u32();
  uint64_t u64();
  std::string str();
  std::span<const uint8_t> bytes32();
  std::span<const uint8_t> take(uint64_t n);
  std::map<std::string, std::string> string_map();
  [[nodiscard]] size_t pos() const { return pos_; }
  [[nodiscard]] size_t left() const { return bytes_.size() - pos_; }

 private:
  template <typename T>
  T get();
  std::span<const uint8_t> bytes_;
  size_t pos_ = 0;
};

}  // namespace argus::record
