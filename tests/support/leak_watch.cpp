#include "tests/support/leak_watch.hpp"

#include "common/launch/shm_files.hpp"

#include <arpa/inet.h>
#include <sched.h>
#include <fcntl.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <vector>

namespace argus::test {
namespace {

bool contains(const uint8_t* data, size_t size, const std::string& marker) {
  return memmem(data, size, marker.data(), marker.size()) != nullptr;
}

}  // namespace

namespace {
// An AF_PACKET socket bound to `interface`, made inside network namespace `netns` when one is
// named: setns() moves only the calling thread, so a thread of its own makes the socket, which
// stays in that namespace for whoever reads it.
int packet_socket(const std::string& interface, const std::string& netns, std::string* error) {
  int fd = -1;
  const auto make = [&] {
    if (!netns.empty()) {
      const int ns = ::open(("/var/run/netns/" + netns).c_str(), O_RDONLY | O_CLOEXEC);
      if (ns < 0 || ::setns(ns, CLONE_NEWNET) != 0) {
        *error = "cannot enter network namespace " + netns + ": " + std::strerror(errno);
        if (ns >= 0) ::close(ns);
        return;
      }
      ::close(ns);
    }
    fd = ::socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
    if (fd < 0) {
      *error = std::string("cannot open a packet socket (needs root): ") + std::strerror(errno);
      return;
    }
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(if_nametoindex(interface.c_str()));
    if (addr.sll_ifindex == 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      *error = "cannot bind to " + interface + ": " + std::strerror(errno);
      ::close(fd);
      fd = -1;
    }
  };
  if (netns.empty()) {
    make();
  } else {
    std::thread(make).join();
  }
  return fd;
}
}  // namespace

LeakWatch::LeakWatch(std::string marker, uint32_t domain_id, const std::string& interface, const std::string& netns)
    : marker_(std::move(marker)),
      first_port_(static_cast<uint16_t>(7400 + 250 * domain_id)),
      last_port_(static_cast<uint16_t>(7400 + 250 * domain_id + 249)) {
  std::string error;
  socket_ = packet_socket(interface, netns, &error);
  if (socket_ < 0) throw std::runtime_error("LeakWatch: " + error);
  timeval tv{0, 100000};  // the sniffer looks at stop_ every 100 ms
  ::setsockopt(socket_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  int buf = 8 << 20;
  ::setsockopt(socket_, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
  sniffer_ = std::thread([this] { sniff(); });
  scanner_ = std::thread([this] { scan_shm(); });
}

LeakWatch::~LeakWatch() {
  stop_ = true;
  sniffer_.join();
  scanner_.join();
  ::close(socket_);
}

void LeakWatch::watch_process(pid_t pid) {
  std::lock_guard<std::mutex> lock(hit_mutex_);
  pids_.push_back(pid);
}

std::string LeakWatch::shm_hit_file() const {
  std::lock_guard<std::mutex> lock(hit_mutex_);
  return hit_file_;
}

void LeakWatch::sniff() {
  std::vector<uint8_t> buf(1 << 17);
  while (!stop_) {
    const ssize_t n = ::recv(socket_, buf.data(), buf.size(), 0);
    if (n <= 0) continue;
    // On lo and on a veth a frame is a 14-byte Ethernet header, then IPv4.
    const auto size = static_cast<size_t>(n);
    if (size < 14 + sizeof(iphdr)) continue;
    iphdr ip{};  // copied out: at offset 14 the header is not 4-byte aligned
    std::memcpy(&ip, buf.data() + 14, sizeof ip);
    if (ip.version != 4 || ip.protocol != IPPROTO_UDP) continue;
    // A datagram larger than the link's MTU (a veth's 1500 bytes; lo's 64 KiB holds any) comes
    // in IP fragments, and only the first carries the UDP header: the others are counted and
    // searched too (on a veth between the test's own namespaces all traffic is the test's).
    const bool first_fragment = (ntohs(ip.frag_off) & 0x1fff) == 0;
    if (first_fragment) {
      const size_t udp_at = 14 + 4 * static_cast<size_t>(ip.ihl);
      if (size < udp_at + sizeof(udphdr)) continue;
      udphdr udp{};
      std::memcpy(&udp, buf.data() + udp_at, sizeof udp);
      const uint16_t port = ntohs(udp.dest);
      if (port < first_port_ || port > last_port_) continue;  // another domain's (another test's)
    }
    ++udp_packets_;
    udp_bytes_ += size;
    if (contains(buf.data(), size, marker_)) ++udp_hits_;
  }
}

bool LeakWatch::holds_marker(int fd) const {
  std::vector<uint8_t> buf(1 << 20);
  const size_t overlap = marker_.size() - 1;  // a marker across two reads is still found
  size_t kept = 0;
  for (;;) {
    const ssize_t n = ::read(fd, buf.data() + kept, buf.size() - kept);
    if (n <= 0) return false;
    const size_t len = kept + static_cast<size_t>(n);
    if (contains(buf.data(), len, marker_)) return true;
    kept = std::min(len, overlap);
    std::memmove(buf.data(), buf.data() + len - kept, kept);
  }
}

void LeakWatch::scan_shm() {
  namespace fs = std::filesystem;
  while (!stop_) {
    std::set<std::string> files;
    {
      std::lock_guard<std::mutex> lock(hit_mutex_);
      for (const pid_t pid : pids_) files.merge(launch::mapped_shm_files(pid));
    }
    for (const std::string& file : files) {
      const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) continue;
      // read(), not mmap(): a mapping shows in /proc/<pid>/maps, and whoever looks there to see
      // whether a segment is still in use (the launcher, a test cleaning up after a kill -9,
      // running beside this one under ctest -j2) would keep another test's dead segment.
      struct stat st {};
      if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 && holds_marker(fd)) {
        ++shm_hits_;
        std::lock_guard<std::mutex> lock(hit_mutex_);
        hit_file_ = fs::path(file).filename().string();
      }
      ::close(fd);
    }
    ++shm_scans_;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace argus::test
