#pragma once
// A DDS domain of its own for each test, so that tests run in parallel (ctest -j2) and other
// DDS users of the host never see each other.

#include <cstdint>
#include <string>

namespace argus::test {

/// A domain id no other argus test on this host holds while this object lives: an id in
/// [1, 100] whose lock file (an flock in a shared temp folder) this process could take.
///
/// Why at most 100: a domain's RTPS ports are 7400 + 250 * id + offsets (RTPS 2.x §9.6.1.1).
/// From id 101 on they reach into the kernel's ephemeral port range (32768-60999 on Debian),
/// where any process' outgoing socket (Fast DDS binds its send sockets to port 0) may already
/// hold the port a participant needs; ids up to 100 keep every port below 32768.
/// Throws when all 100 are taken (a leak of leases, not something to share silently).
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
