#pragma once
// Number formatting for summaries and logs that people read and tests compare: fixed
// precision, so that the same value always gives the same text.

#include <sstream>
#include <string>

namespace argus::format {

/// `v` with exactly `digits` digits after the point ("83.20" for 83.2, 2).
[[nodiscard]] inline std::string fixed(double v, int digits = 2) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}

}  // namespace argus::format
