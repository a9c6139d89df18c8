#include "common/record/mcap_format.hpp"

#include <zlib.h>

#include "common/core/error.hpp"

namespace argus::record {

uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc) {
  // zlib's crc32 takes uInt lengths: feed large ranges in pieces.
  uLong c = crc;
  size_t off = 0;
  while (off < bytes.size()) {
    const size_t n = std::min<size_t>(bytes.size() - off, 1u << 30);
    c = ::crc32(c, bytes.data() + off, static_cast<uInt>(n));
    off += n;
  }
  return static_cast<uint32_t>(c);
}

void Buffer::str(std::string_view s) {
  u32(static_cast<uint32_t>(s.size()));
  bytes_.insert(bytes_.end(), s.begin(), s.end());
}

void Buffer::bytes32(std::span<const uint8_t> b) {
  u32(static_cast<uint32_t>(b.size()));
  raw(b);
}

void Buffer::string_map(const std::map<std::string, std::string>& m) {
  Buffer inner;
  for (const auto& [k, v] : m) {
    inner.str(k);
    inner.str(v);
  }
  u32(static_cast<uint32_t>(inner.size()));
  raw(inner.data());
}

size_t Buffer::begin_record(Opcode op) {
  u8(static_cast<uint8_t>(op));
  const size_t start = bytes_.size();
  u64(0);
  return start;
}

void Buffer::end_record(size_t start) {
  const uint64_t len = bytes_.size() - start - 8;
  for (size_t i = 0; i < 8; ++i) bytes_[start + i] = static_cast<uint8_t>(len >> (8 * i));
}

template <typename T>
T Cursor::get() {
  if (left() < sizeof(T)) {
    throw runtime_error("MCAP record ends early: " + std::to_string(sizeof(T)) +
                        " bytes needed at offset " + std::to_string(pos_) + ", " +
                        std::to_string(left()) + " left");
  }
  T v = 0;
  for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(bytes_[pos_ + i]) << (8 * i));
  pos_ += sizeof(T);
  return v;
}

uint8_t Cursor::u8() { return get<uint8_t>(); }
uint16_t Cursor::u16() { return get<uint16_t>(); }
uint32_t Cursor::u32() { return get<uint32_t>(); }
uint64_t Cursor::u64() { return get<uint64_t>(); }

std::span<const uint8_t> Cursor::take(uint64_t n) {
  if (n > left()) {
    throw runtime_error("MCAP field of " + std::to_string(n) + " bytes at offset " +
                        std::to_string(pos_) + " runs past its record (" + std::to_string(left()) +
                        " left)");
  }
  auto s = bytes_.subspan(pos_, static_cast<size_t>(n));
  pos_ += static_cast<size_t>(n);
  return s;
}

std::string Cursor::str() {
  const auto b = take(u32());
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

std::span<const uint8_t> Cursor::bytes32() { return take(u32()); }

std::map<std::string, std::string> Cursor::string_map() {
  Cursor inner(take(u32()));
  std::map<std::string, std::string> m;
  while (inner.left() > 0) {
    std::string k = inner.str();
    m[k] = inner.str();
  }
  return m;
}

}  // namespace argus::record
