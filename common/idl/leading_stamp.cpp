#include "common/idl/leading_stamp.hpp"

namespace argus::idl {

bool has_leading_stamp(const Type& type) {
  const Type* t = &type;
  // Descend through leading struct members: Header { stamp_ns ... } or stamp_ns itself.
  for (int depth = 0; depth < 4 && t->kind == Kind::kStruct && !t->members.empty(); ++depth) {
    const Member& first = t->members.front();
    if (!first.array_dims.empty()) return false;
    if (first.type->kind == Kind::kInt64 && first.name == "stamp_ns") return true;
    t = first.type.get();
  }
  return false;
}

std::optional<int64_t> leading_stamp_ns(const Type& type, std::span<const uint8_t> payload) {
  // A leading int64 sits at body offset 0 in XCDR1 (aligned to 8 from the body start).
  if (!has_leading_stamp(type) || payload.size() < 12 || payload[0] != 0 || payload[1] > 1) {
    return std::nullopt;
  }
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    const uint8_t b = payload[4 + static_cast<size_t>(i)];
    v |= payload[1] == 1 ? static_cast<uint64_t>(b) << (8 * i) : static_cast<uint64_t>(b) << (8 * (7 - i));
  }
  return static_cast<int64_t>(v);
}

}  // namespace argus::idl
