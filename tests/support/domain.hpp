#pragma once
// A DDS domain of its own for each test, so that tests run in parallel (ctest -j2) and other
// DDS users of the host never see each other.

#include <cstdint>
#include <string>

namespace argus::test {

/// A random domain id in [1, 200] (Fast DDS cannot use ids above 232).
[[nodiscard]] uint32_t random_domain();

/// A domain id no other argus test on this host holds while this object lives: a random id
/// in [1, 200] whose lock file (an flock in the temp folder) this process could take.
class DomainLease {
 public:
  DomainLease();
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  [[nodiscard]] uint32_t id() const { return id_; }
  [[nodiscard]] std::string str() const { return std::to_string(id_); }

 private:
  uint32_t id_ = 0;
  int fd_ = -1;
};

/// A name unique to this process and call, for topics and files of one test.
[[nodiscard]] std::string unique_name(const std::string& prefix);

}  // namespace argus::test
