#pragma once
// Looks for a byte string where it must not be (issue 11, DDS Security): in every packet that
// crosses the loopback interface (an AF_PACKET socket on "lo": needs root) and in every file
// of /dev/shm (Fast DDS' shared-memory segments and data-sharing pools), while it lives.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace argus::test {

class LeakWatch {
 public:
  /// Starts watching for `marker`. Throws std::runtime_error when the packet socket cannot be
  /// opened (not root).
  explicit LeakWatch(std::string marker);
  ~LeakWatch();
  LeakWatch(const LeakWatch&) = delete;
  LeakWatch& operator=(const LeakWatch&) = delete;

  /// Loopback UDP datagrams seen, and how many of them held the marker.
  [[nodiscard]] uint64_t udp_packets() const { return udp_packets_.load(); }
  [[nodiscard]] uint64_t udp_hits() const { return udp_hits_.load(); }
  /// Scans of /dev/shm done, and files found holding the marker (a file counts once per scan).
  [[nodiscard]] uint64_t shm_scans() const { return shm_scans_.load(); }
  [[nodiscard]] uint64_t shm_hits() const { return shm_hits_.load(); }
  /// Name of the last /dev/shm file that held the marker.
  [[nodiscard]] std::string shm_hit_file() const;

 private:
  void sniff();
  void scan_shm();
  bool holds_marker(int fd) const;  // reads the file from its current offset to the end

  std::string marker_;
  int socket_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> udp_packets_{0}, udp_hits_{0}, shm_scans_{0}, shm_hits_{0};
  mutable std::mutex hit_mutex_;
  std::string hit_file_;  // guarded by hit_mutex_
  std::thread sniffer_, scanner_;
};

}  // namespace argus::test
