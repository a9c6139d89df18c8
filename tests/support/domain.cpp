#include "tests/support/domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <random>
#include <stdexcept>

namespace argus::test {

namespace {
constexpr uint32_t kDomains = 100;  // ids 1..100: see domain.hpp for why not more

// Lock files live in one folder of their own; they stay (empty) for reuse: removing a file
// that another process may be about to lock would break the exclusion. The folder is sticky
// and world-writable, like /tmp, so that runs by different users share the exclusion; the
// files are opened read-only (flock needs no write access) so any user can lock any of them.
std::string lock_dir() {
  const std::string dir = "/tmp/argus-test-domains";
  if (::mkdir(dir.c_str(), 01777) == 0) ::chmod(dir.c_str(), 01777);  // mkdir's mode is umasked
  return dir;
}
}  // namespace

DomainLease::DomainLease() {
  std::random_device rd;
  const uint32_t start = 1 + rd() % kDomains;
  const std::string dir = lock_dir();
  for (uint32_t i = 0; i < kDomains; ++i) {
    const uint32_t id = 1 + (start - 1 + i) % kDomains;
    const std::string path = dir + "/domain_" + std::to_string(id) + ".lock";
    int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0444);
    if (fd < 0) continue;
    ::fchmod(fd, 0444);
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("DomainLease: all " + std::to_string(kDomains) + " test domains in " + dir +
                           " are locked by other processes (a leak of test processes?)");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock; the empty lock file stays for reuse
}

std::string unique_name(const std::string& prefix) {
  static std::atomic<int> counter{0};
  std::random_device rd;
  return prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
         std::to_string(rd() % 100000);
}

}  // namespace argus::test
