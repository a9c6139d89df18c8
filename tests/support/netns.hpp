#pragma once
// Two "hosts" on one machine for the multi-host tests (issue 11): two network namespaces made
// by the test itself, joined by a veth pair on a /24 of their own, each with its loopback up.
// Processes run in one with `ip netns exec`. Needs root; everything is deleted at the end.

#include <cstdint>
#include <string>
#include <vector>

namespace argus::test {

class NetnsPair {
 public:
  /// `multicast`: a 224.0.0.0/4 route over the veth in both (plain LAN discovery); without
  /// it only unicast crosses (discovery through a server). Throws std::runtime_error when
  /// the namespaces cannot be made (not root, no iproute2).
  explicit NetnsPair(bool multicast);
  ~NetnsPair();
  NetnsPair(const NetnsPair&) = delete;
  NetnsPair& operator=(const NetnsPair&) = delete;

  /// Namespace names and addresses of host 0 and host 1.
  [[nodiscard]] const std::string& name(int host) const { return names_[host]; }
  [[nodiscard]] const std::string& address(int host) const { return addresses_[host]; }
  /// The host's end of the veth pair (an interface inside its namespace).
  [[nodiscard]] const std::string& veth(int host) const { return veths_[host]; }
  /// The argument vector that runs `binary args...` inside `host` (for test::Process with
  /// binary "/usr/sbin/ip" or `ip_binary()`).
  [[nodiscard]] std::vector<std::string> exec_args(int host, const std::string& binary,
                                                   const std::vector<std::string>& args) const;
  /// Bytes host `host` sent over its end of the veth so far.
  [[nodiscard]] uint64_t tx_bytes(int host) const;

 private:
  void remove() noexcept;             // both namespaces, if they exist
  void wait_until_running() const;    // both veth ends operationally up (IFF_RUNNING)
  std::string names_[2], addresses_[2], veths_[2];
};

/// Path of `ip` (iproute2).
[[nodiscard]] std::string ip_binary();

}  // namespace argus::test
