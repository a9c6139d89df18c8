#include "tests/support/domain.hpp"

#include <unistd.h>

#include <atomic>
#include <random>

namespace argus::test {

uint32_t random_domain() {
  std::random_device rd;
  return 1 + rd() % 200;
}

std::string unique_name(const std::string& prefix) {
  static std::atomic<int> counter{0};
  std::random_device rd;
  return prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
         std::to_string(rd() % 100000);
}

}  // namespace argus::test
