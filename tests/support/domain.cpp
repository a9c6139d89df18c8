#include "tests/support/domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <random>

namespace argus::test {

uint32_t random_domain() {
  std::random_device rd;
  return 1 + rd() % 200;
}

namespace {
// Lock files live in one folder of their own; they stay (empty) for reuse: removing a file
// that another process may be about to lock would break the exclusion.
std::string lock_dir() {
  const std::string dir = "/tmp/argus-test-domains";
  ::mkdir(dir.c_str(), 0777);
  return dir;
}
}  // namespace

DomainLease::DomainLease() {
  const uint32_t start = random_domain();
  for (uint32_t i = 0; i < 200; ++i) {
    const uint32_t id = 1 + (start - 1 + i) % 200;
    const std::string path = lock_dir() + "/domain_" + std::to_string(id) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  id_ = start;  // every lock taken: share a domain rather than fail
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
