#pragma once
// Shapes of a decoded sample for `argus topic echo`: one field of it (--field), without its
// arrays (--no-arrays), or flat columns (--csv). Pure.

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "common/idl/idl_types.hpp"

namespace argus::introspect {

using json = nlohmann::ordered_json;

/// Checks `path` ("header.stamp_ns", "tracks[0].id", "distortion.2") against `type` before any
/// sample comes. Throws argus::Error (usage) naming the part the type lacks and the fields it has.
void check_field_path(const idl::Type& type, const std::string& path);

/// The value at `path` in `sample`; null when a sequence is shorter than an index of the path.
[[nodiscard]] json select_field(const json& sample, const std::string& path);

/// `sample` without arrays and without the summaries of byte sequences ({"bytes", "fnv1a"}).
[[nodiscard]] json without_arrays(const json& sample);

/// (column, value) pairs: nested names joined by '.', array elements as name[i]. A scalar
/// sample is one column named `name`.
[[nodiscard]] std::vector<std::pair<std::string, json>> flatten(const json& sample, const std::string& name = "value");

/// One CSV field: numbers and booleans as JSON writes them, strings quoted when they must be
/// (RFC 4180), null empty.
[[nodiscard]] std::string csv_field(const json& v);

}  // namespace argus::introspect
