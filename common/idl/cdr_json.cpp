#include "common/idl/cdr_json.hpp"

#include <sstream>

#include "common/core/checksum.hpp"
#include "common/core/utf8.hpp"
#include "common/idl/cdr_walk.hpp"

namespace argus::idl {
namespace {

using json = nlohmann::ordered_json;

json bytes_summary(std::span<const uint8_t> b) {
  std::ostringstream h;
  h << std::hex;
  h.width(16);
  h.fill('0');
  h << fnv1a64(b);
  return json{{"bytes", b.size()}, {"fnv1a", h.str()}};
}

/// walk_cdr's builder for JSON.
struct JsonBuilder {
  using Value = json;
  const JsonOptions& options;

  template <typename T>
  Value scalar(T v) {
    return v;
  }
  // A sample's string is bytes: JSON needs valid UTF-8 (dump() throws otherwise).
  Value string(std::string_view s) { return valid_utf8(s); }
  Value enumerator(const Type& e, uint32_t v) {
    return v < e.enumerators.size() ? json(e.enumerators[v]) : json(v);
  }
  Value bytes(const Type& element, std::span<const uint8_t> run) {
    if (options.max_bytes_inline > 0 && run.size() > options.max_bytes_inline) return bytes_summary(run);
    json arr = json::array();
    for (const uint8_t c : run) {
      switch (element.kind) {
        case Kind::kChar: arr.push_back(valid_utf8(std::string(1, static_cast<char>(c)))); break;
        case Kind::kInt8: arr.push_back(static_cast<int8_t>(c)); break;
        default: arr.push_back(c); break;
      }
    }
    return arr;
  }
  Value list(size_t /*n*/) { return json::array(); }
  void push(Value& l, Value&& item) { l.push_back(std::move(item)); }
  Value object(const Type& /*t*/) { return json::object(); }
  void set(Value& o, const std::string& name, Value&& v) { o[name] = std::move(v); }
};

}  // namespace

nlohmann::ordered_json cdr_to_json(const Type& type, std::span<const uint8_t> payload,
                                   const JsonOptions& options) {
  CdrReader reader = CdrReader::of_payload(payload);
  JsonBuilder builder{options};
  return walk_cdr(type, reader, builder);
}

}  // namespace argus::idl
