#pragma once
// The leading stamp of a sample: its Header.stamp_ns when the type starts with a
// Header (every argus message does) or with an int64 stamp_ns (Clock), read from the CDR bytes
// without decoding the rest: the recorder's publish time, `argus topic delay`'s stamp. Pure.

#include <cstdint>
#include <optional>
#include <span>

#include "common/idl/idl_types.hpp"

namespace argus::idl {

/// True if samples of `type` start with a stamp this module can read.
[[nodiscard]] bool has_leading_stamp(const Type& type);

/// The leading stamp of `payload` (encapsulation header included), if the type has one and
/// the bytes hold it.
[[nodiscard]] std::optional<int64_t> leading_stamp_ns(const Type& type,
                                                      std::span<const uint8_t> payload);

}  // namespace argus::idl
