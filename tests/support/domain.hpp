#pragma once
// A DDS domain of its own for each test, so that tests run in parallel (ctest -j2) and other
// DDS users of the host never see each other.

#include <cstdint>
#include <string>

namespace argus::test {

/// A random domain id in [1, 200] (Fast DDS cannot use ids above 232).
[[nodiscard]] uint32_t random_domain();

/// A name unique to this process and call, for topics and files of one test.
[[nodiscard]] std::string unique_name(const std::string& prefix);

}  // namespace argus::test
