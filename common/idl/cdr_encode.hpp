#pragma once
// The other direction of cdr_walk: the CDR bytes (XCDR1 little endian, encapsulation header
// included, as Fast DDS sends them) of a sample given as JSON values, driven by the IDL type
// model. For `argus topic pub` and tests: any argus type from its field values, no compiled-in
// knowledge of the type.
//
// Structs are objects: a field left out is zero (0, false, "", empty sequence, the first
// enumerator), a field the type lacks is an error. Enums take their name or their number. Every
// value is checked against its type (range of integers, bounds of strings and sequences, the
// length of fixed arrays) and an error names the field's path ("tracks[2].box_px.x_px").

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "common/idl/idl_types.hpp"

namespace argus::idl {

/// Throws argus::Error (usage) naming the path of the first value that does not fit.
[[nodiscard]] std::vector<uint8_t> json_to_cdr(const Type& type, const nlohmann::ordered_json& value);

/// Parses the text a person types for a sample: JSON, or YAML's flow form of it (`{x: 1,
/// name: a}`, as `ros2 topic pub` takes). Throws argus::Error (usage) saying where it fails.
[[nodiscard]] nlohmann::ordered_json parse_sample_text(const std::string& text);

}  // namespace argus::idl
