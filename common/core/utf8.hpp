#pragma once
// Text from the wire or from a file is bytes; JSON (nlohmann::json::dump) wants valid UTF-8
// and throws on anything else. Strings decoded from CDR samples or read from recordings go
// through valid_utf8() before they become JSON values.

#include <string>
#include <string_view>

namespace argus {

/// `s` with every byte that does not belong to a well-formed UTF-8 sequence (Unicode 3-7:
/// no overlong forms, no surrogates, nothing above U+10FFFF) replaced by U+FFFD. Valid
/// text comes back unchanged.
[[nodiscard]] std::string valid_utf8(std::string_view s);

}  // namespace argus
