#pragma once
// Looks for a byte string where it must not be (issue 11, DDS Security): in every UDP datagram
// of one DDS domain that crosses the loopback interface (an AF_PACKET socket on "lo": needs
// root) and in every /dev/shm file (Fast DDS' shared-memory segments and data-sharing pools)
// that the watched processes map, while it lives.
//
// Scoped to the run's domain and processes so that tests running beside it (ctest -j2), and
// segments an earlier run left behind after a kill -9, are neither counted nor blamed.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <sys/types.h>

namespace argus::test {

class LeakWatch {
 public:
  /// Starts watching for `marker` in the traffic of DDS domain `domain_id` (its RTPS ports,
  /// 7400 + 250 * id .. + 249) on network interface `interface` of network namespace `netns`
  /// (empty: this process' own, e.g. "lo"). Throws std::runtime_error when the packet socket
  /// cannot be opened (not root, no such namespace or interface).
  LeakWatch(std::string marker, uint32_t domain_id, const std::string& interface = "lo",
            const std::string& netns = "");
  ~LeakWatch();
  LeakWatch(const LeakWatch&) = delete;
  LeakWatch& operator=(const LeakWatch&) = delete;

  /// From now on, also scans the /dev/shm files that process `pid` maps.
  void watch_process(pid_t pid);

  /// UDP packets of the domain seen on the interface (each IP fragment of a datagram larger than
  /// the link's MTU counts), their bytes,, and how many of them held the marker.
  [[nodiscard]] uint64_t udp_packets() const { return udp_packets_.load(); }
  [[nodiscard]] uint64_t udp_bytes() const { return udp_bytes_.load(); }
  [[nodiscard]] uint64_t udp_hits() const { return udp_hits_.load(); }
  /// Scans of the watched processes' /dev/shm files done, and files found holding the marker (a file counts once per scan).
  [[nodiscard]] uint64_t shm_scans() const { return shm_scans_.load(); }
  [[nodiscard]] uint64_t shm_hits() const { return shm_hits_.load(); }
  /// Name of the last /dev/shm file that held the marker.
  [[nodiscard]] std::string shm_hit_file() const;

 private:
  void sniff();
  void scan_shm();
  bool holds_marker(int fd) const;  // reads the file from its current offset to the end

  std::string marker_;
  uint16_t first_port_ = 0, last_port_ = 0;  // the domain's RTPS port range
  int socket_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> udp_packets_{0}, udp_bytes_{0}, udp_hits_{0}, shm_scans_{0}, shm_hits_{0};
  mutable std::mutex hit_mutex_;
  std::string hit_file_;      // guarded by hit_mutex_
  std::vector<pid_t> pids_;  // guarded by hit_mutex_
  std::thread sniffer_, scanner_;
};

}  // namespace argus::test
