#pragma once
// Decodes the CDR bytes of a sample (XCDR1, as Fast DDS sends them: 4-byte encapsulation
// header, then the body, little or big endian) into JSON, driven by the IDL type model.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <span>
#include <string>

#include "common/idl/idl_types.hpp"

namespace argus::idl {

struct JsonOptions {
  /// Octet/char sequences and arrays longer than this print as {"bytes": N, "fnv1a": "..."}
  /// instead of every value (an image is a million numbers). 0 = always in full.
  size_t max_bytes_inline = 64;
};

/// Decodes `payload` (encapsulation header included) as `type`. Throws argus::Error
/// (runtime) saying where the bytes end or do not fit the type.
[[nodiscard]] nlohmann::ordered_json cdr_to_json(const Type& type, std::span<const uint8_t> payload,
                                                 const JsonOptions& options = {});

}  // namespace argus::idl
