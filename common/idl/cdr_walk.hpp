#pragma once
// Walks the CDR bytes of a sample (XCDR1, as Fast DDS sends them: 4-byte encapsulation header,
// then the body, little or big endian) along the IDL type model, handing each value to a
// builder that makes the caller's representation: JSON (cdr_json), Python objects (the argus
// Python module), ... One walk, so every representation decodes the same bytes the same way.
//
// A Builder provides:
//   using Value = ...;
//   Value scalar(T v)            for bool, int8_t ... uint64_t, float, double
//   Value string(std::string_view bytes)           raw bytes, not checked as UTF-8
//   Value enumerator(const Type& e, uint32_t v)    v may be out of e's range
//   Value bytes(const Type& element, std::span<const uint8_t> run)
//                                                  a sequence or array of char/octet/int8/uint8
//   Value list(size_t n)  +  void push(Value& list, Value&& item)
//   Value object(const Type& s)  +  void set(Value& object, const std::string& name, Value&& v)

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "common/core/error.hpp"
#include "common/idl/idl_types.hpp"

namespace argus::idl {

/// Bounds-checked XCDR1 reading of a sample's body.
class CdrReader {
 public:
  CdrReader(std::span<const uint8_t> body, bool little_endian)
      : body_(body), swap_(little_endian != (std::endian::native == std::endian::little)) {}

  /// The reader of a whole payload (encapsulation header included). Throws argus::Error
  /// (runtime) for a payload that is too short or not plain CDR.
  static CdrReader of_payload(std::span<const uint8_t> payload) {
    if (payload.size() < 4) throw runtime_error("payload shorter than its encapsulation header");
    // Representation identifier: 00 00 = CDR big endian, 00 01 = CDR little endian.
    if (payload[0] != 0 || payload[1] > 1) {
      throw runtime_error("unsupported CDR encapsulation " + std::to_string(payload[0]) + " " +
                          std::to_string(payload[1]) + " (XCDR1 only)");
    }
    return CdrReader(payload.subspan(4), payload[1] == 1);
  }

  template <typename T>
  T read() {
    align(sizeof(T));
    need(sizeof(T));
    T v{};
    std::memcpy(&v, body_.data() + pos_, sizeof(T));
    if (swap_ && sizeof(T) > 1) {
      auto* b = reinterpret_cast<uint8_t*>(&v);
      std::reverse(b, b + sizeof(T));
    }
    pos_ += sizeof(T);
    return v;
  }
  std::span<const uint8_t> bytes(size_t n) {
    need(n);
    auto s = body_.subspan(pos_, n);
    pos_ += n;
    return s;
  }
  void align(size_t n) {
    // XCDR1: primitives align to their size, relative to the start of the body.
    const size_t a = std::min<size_t>(n, 8);
    pos_ = (pos_ + a - 1) / a * a;
  }
  [[nodiscard]] size_t pos() const { return pos_; }

 private:
  void need(size_t n) const {
    if (pos_ + n > body_.size()) {
      throw runtime_error("CDR data ends at byte " + std::to_string(body_.size()) + ", " +
                          std::to_string(pos_ + n) + " needed");
    }
  }
  std::span<const uint8_t> body_;
  size_t pos_ = 0;
  bool swap_;
};

[[nodiscard]] inline bool is_byte_kind(Kind k) {
  return k == Kind::kOctet || k == Kind::kUInt8 || k == Kind::kInt8 || k == Kind::kChar;
}

template <typename Builder>
typename Builder::Value walk_cdr(const Type& t, CdrReader& r, Builder& b);

namespace detail {

template <typename Builder>
typename Builder::Value walk_n(const Type& element, size_t n, CdrReader& r, Builder& b) {
  if (is_byte_kind(element.kind)) return b.bytes(element, r.bytes(n));
  auto list = b.list(n);
  for (size_t i = 0; i < n; ++i) b.push(list, walk_cdr(element, r, b));
  return list;
}

template <typename Builder>
typename Builder::Value walk_array(const Member& m, size_t dim, CdrReader& r, Builder& b) {
  // Fixed arrays: nested, outermost dimension first.
  if (dim + 1 == m.array_dims.size()) return walk_n(*m.type, m.array_dims[dim], r, b);
  auto list = b.list(m.array_dims[dim]);
  for (uint32_t i = 0; i < m.array_dims[dim]; ++i) b.push(list, walk_array(m, dim + 1, r, b));
  return list;
}

}  // namespace detail

/// Decodes one value of `t` from `r`. Throws argus::Error (runtime) saying where the bytes end
/// or do not fit the type.
template <typename Builder>
typename Builder::Value walk_cdr(const Type& t, CdrReader& r, Builder& b) {
  switch (t.kind) {
    case Kind::kBool: return b.scalar(r.read<uint8_t>() != 0);
    case Kind::kChar: return b.string(std::string_view(reinterpret_cast<const char*>(r.bytes(1).data()), 1));
    case Kind::kOctet:
    case Kind::kUInt8: return b.scalar(r.read<uint8_t>());
    case Kind::kInt8: return b.scalar(r.read<int8_t>());
    case Kind::kInt16: return b.scalar(r.read<int16_t>());
    case Kind::kUInt16: return b.scalar(r.read<uint16_t>());
    case Kind::kInt32: return b.scalar(r.read<int32_t>());
    case Kind::kUInt32: return b.scalar(r.read<uint32_t>());
    case Kind::kInt64: return b.scalar(r.read<int64_t>());
    case Kind::kUInt64: return b.scalar(r.read<uint64_t>());
    case Kind::kFloat: return b.scalar(r.read<float>());
    case Kind::kDouble: return b.scalar(r.read<double>());
    case Kind::kString: {
      const auto len = r.read<uint32_t>();  // includes the terminating NUL
      if (len == 0) return b.string({});
      const auto s = r.bytes(len);
      return b.string(std::string_view(reinterpret_cast<const char*>(s.data()), len - 1));
    }
    case Kind::kSequence: {
      const auto n = r.read<uint32_t>();
      if (t.bound > 0 && n > t.bound) {
        throw runtime_error("sequence of " + std::to_string(n) + " elements exceeds its bound " +
                            std::to_string(t.bound));
      }
      return detail::walk_n(*t.element, n, r, b);
    }
    case Kind::kEnum: return b.enumerator(t, r.read<uint32_t>());
    case Kind::kStruct: {
      auto object = b.object(t);
      for (const auto& m : t.members) {
        b.set(object, m.name, m.array_dims.empty() ? walk_cdr(*m.type, r, b) : detail::walk_array(m, 0, r, b));
      }
      return object;
    }
  }
  throw runtime_error("type " + t.name + " has a kind the decoder does not know");
}

}  // namespace argus::idl
