#include "tests/support/netns.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>

#include "tests/support/process.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

void ip(const std::vector<std::string>& args) {
  Process p(ip_binary(), args);
  const auto rc = p.wait(20s);
  if (rc != 0) {
    std::string cmd = "ip";
    for (const auto& a : args) cmd += " " + a;
    throw std::runtime_error("NetnsPair: '" + cmd + "' failed: " + p.err());
  }
}

}  // namespace

std::string ip_binary() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
    if (::access(p, X_OK) == 0) return p;
  }
  throw std::runtime_error("NetnsPair: no `ip` (apt-get install iproute2)");
}

NetnsPair::NetnsPair(bool multicast) {
  if (::geteuid() != 0) throw std::runtime_error("NetnsPair: network namespaces need root");
  static std::atomic<int> counter{0};
  const int n = counter++;
  const int pid = static_cast<int>(::getpid());
  const std::string tag = std::to_string(pid) + "-" + std::to_string(n);
  // A /24 per pair: 10.(100 + pid % 100).(n % 250).0/24, so parallel tests do not collide.
  const std::string net = "10." + std::to_string(100 + pid % 100) + "." + std::to_string(n % 250) + ".";
  for (int h = 0; h < 2; ++h) {
    names_[h] = "argus-" + tag + (h == 0 ? "-a" : "-b");
    addresses_[h] = net + std::to_string(h + 1);
    veths_[h] = "av" + std::to_string(pid % 100000) + (h == 0 ? "a" : "b") + std::to_string(n % 10);
  }
  try {
    for (int h = 0; h < 2; ++h) ip({"netns", "add", names_[h]});
    ip({"link", "add", veths_[0], "netns", names_[0], "type", "veth", "peer", "name", veths_[1], "netns", names_[1]});
    for (int h = 0; h < 2; ++h) {
      ip({"-n", names_[h], "link", "set", "lo", "up"});
      ip({"-n", names_[h], "addr", "add", addresses_[h] + "/24", "dev", veths_[h]});
      ip({"-n", names_[h], "link", "set", veths_[h], "up"});
      if (multicast) ip({"-n", names_[h], "route", "add", "224.0.0.0/4", "dev", veths_[h]});
    }
    wait_until_running();
  } catch (...) {
    remove();
    throw;
  }
}

NetnsPair::~NetnsPair() { remove(); }

void NetnsPair::wait_until_running() const {
  // `ip link set up` returns before the kernel marks the link's operational state up, and until
  // then the interface lacks IFF_RUNNING. Fast DDS lists only running interfaces when a
  // participant is made; with none but loopback it announces 127.0.0.1 and stays unreachable
  // from the other host for its whole life (seen: a recorder started that early announced
  // only loopback locators, and the discovery server's replies went to host A's own
  // loopback). A real host's network is up before its services start; so is this one's.
  for (int h = 0; h < 2; ++h) {
    const std::string operstate = "/sys/class/net/" + veths_[h] + "/operstate";
    std::string last;
    const bool up = eventually(
        [&] {
          Process p(ip_binary(), exec_args(h, "/bin/cat", {operstate}));
          last = p.wait(10s) == 0 ? p.out() : p.err();
          return last.rfind("up", 0) == 0;
        },
        10s);
    if (!up) throw std::runtime_error("NetnsPair: " + veths_[h] + " in " + names_[h] + " is not up after 10 s: " + last);
  }
}

void NetnsPair::remove() noexcept {
  // Deleting a namespace deletes its end of the veth, and with it the pair.
  for (int h = 0; h < 2; ++h) {
    Process p(ip_binary(), {"netns", "del", names_[h]});
    (void)p.wait(10s);
  }
}

std::vector<std::string> NetnsPair::exec_args(int host, const std::string& binary,
                                              const std::vector<std::string>& args) const {
  std::vector<std::string> a{"netns", "exec", names_[host], binary};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

uint64_t NetnsPair::tx_bytes(int host) const {
  Process p(ip_binary(), exec_args(host, "/bin/cat", {"/sys/class/net/" + veths_[host] + "/statistics/tx_bytes"}));
  if (p.wait(10s) != 0) throw std::runtime_error("NetnsPair: cannot read tx_bytes: " + p.err());
  return std::stoull(p.out());
}

}  // namespace argus::test
