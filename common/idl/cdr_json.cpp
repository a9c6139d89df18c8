#include "common/idl/cdr_json.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <functional>
#include <sstream>

#include "common/core/checksum.hpp"
#include "common/core/error.hpp"
#include "common/core/utf8.hpp"

namespace argus::idl {
namespace {

class CdrReader {
 public:
  CdrReader(std::span<const uint8_t> body, bool little_endian)
      : body_(body), swap_(little_endian != (std::endian::native == std::endian::little)) {}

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
      throw runtime_error("CDR data ends at byte " + std::to_string(body_.size()) +
                          ", " + std::to_string(pos_ + n) + " needed");
    }
  }
  std::span<const uint8_t> body_;
  size_t pos_ = 0;
  bool swap_;
};

using json = nlohmann::ordered_json;

json decode(const Type& t, CdrReader& r, const JsonOptions& o);

bool is_byte(const Type& t) {
  return t.kind == Kind::kOctet || t.kind == Kind::kUInt8 || t.kind == Kind::kInt8 ||
         t.kind == Kind::kChar;
}

json bytes_summary(std::span<const uint8_t> b) {
  std::ostringstream h;
  h << std::hex;
  h.width(16);
  h.fill('0');
  h << fnv1a64(b);
  return json{{"bytes", b.size()}, {"fnv1a", h.str()}};
}

json decode_n(const Type& elem, size_t n, CdrReader& r, const JsonOptions& o) {
  if (is_byte(elem) && o.max_bytes_inline > 0 && n > o.max_bytes_inline) {
    return bytes_summary(r.bytes(n));
  }
  json arr = json::array();
  for (size_t i = 0; i < n; ++i) arr.push_back(decode(elem, r, o));
  return arr;
}

json decode_member(const Member& m, CdrReader& r, const JsonOptions& o) {
  if (m.array_dims.empty()) return decode(*m.type, r, o);
  // Fixed arrays: nested, outermost dimension first.
  std::function<json(size_t)> dim = [&](size_t d) -> json {
    if (d + 1 == m.array_dims.size()) return decode_n(*m.type, m.array_dims[d], r, o);
    json arr = json::array();
    for (uint32_t i = 0; i < m.array_dims[d]; ++i) arr.push_back(dim(d + 1));
    return arr;
  };
  return dim(0);
}

json decode(const Type& t, CdrReader& r, const JsonOptions& o) {
  switch (t.kind) {
    case Kind::kBool: return r.read<uint8_t>() != 0;
    case Kind::kChar: return valid_utf8(std::string(1, static_cast<char>(r.read<uint8_t>())));
    case Kind::kOctet:
    case Kind::kUInt8: return r.read<uint8_t>();
    case Kind::kInt8: return r.read<int8_t>();
    case Kind::kInt16: return r.read<int16_t>();
    case Kind::kUInt16: return r.read<uint16_t>();
    case Kind::kInt32: return r.read<int32_t>();
    case Kind::kUInt32: return r.read<uint32_t>();
    case Kind::kInt64: return r.read<int64_t>();
    case Kind::kUInt64: return r.read<uint64_t>();
    case Kind::kFloat: return r.read<float>();
    case Kind::kDouble: return r.read<double>();
    case Kind::kString: {
      const auto len = r.read<uint32_t>();  // includes the terminating NUL
      if (len == 0) return std::string();
      const auto b = r.bytes(len);
      // A sample's string is bytes: JSON needs valid UTF-8 (dump() throws otherwise).
      return valid_utf8(std::string_view(reinterpret_cast<const char*>(b.data()), len - 1));
    }
    case Kind::kSequence: {
      const auto n = r.read<uint32_t>();
      if (t.bound > 0 && n > t.bound) {
        throw runtime_error("sequence of " + std::to_string(n) + " elements exceeds its bound " +
                            std::to_string(t.bound));
      }
      return decode_n(*t.element, n, r, o);
    }
    case Kind::kEnum: {
      const auto v = r.read<uint32_t>();
      return v < t.enumerators.size() ? json(t.enumerators[v]) : json(v);
    }
    case Kind::kStruct: {
      json obj = json::object();
      for (const auto& m : t.members) obj[m.name] = decode_member(m, r, o);
      return obj;
    }
  }
  return nullptr;
}

}  // namespace

nlohmann::ordered_json cdr_to_json(const Type& type, std::span<const uint8_t> payload,
                                   const JsonOptions& options) {
  if (payload.size() < 4) throw runtime_error("payload shorter than its encapsulation header");
  // Representation identifier: 00 00 = CDR big endian, 00 01 = CDR little endian.
  if (payload[0] != 0 || payload[1] > 1) {
    throw runtime_error("unsupported CDR encapsulation " + std::to_string(payload[0]) + " " +
                        std::to_string(payload[1]) + " (XCDR1 only)");
  }
  CdrReader reader(payload.subspan(4), payload[1] == 1);
  return decode(type, reader, options);
}

}  // namespace argus::idl
