// A service stopped by SIGTERM (or SIGINT) exits 0 within 1 s and leaves no /dev/shm file.

#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <thread>

#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

void check_clean_stop(int sig) {
  DomainLease domain;
  Process camera(binary_path("argus-camera"),
                 {"--domain", domain.str(), "--topic", unique_name("it_stop") + "/image",
                  "--rate", "30"});
  // Up when it publishes and has mapped its DDS shared memory.
  ASSERT_TRUE(eventually(
      [&] {
        return camera.err().find("publishing on") != std::string::npos &&
               !mapped_shm_files(camera.pid()).empty();
      },
      20s))
      << camera.err();
  std::this_thread::sleep_for(300ms);  // a few frames out
  const auto shm = mapped_shm_files(camera.pid());
  ASSERT_FALSE(shm.empty());

  const auto t0 = std::chrono::steady_clock::now();
  camera.signal(sig);
  const auto code = camera.wait(5s);
  const auto took = std::chrono::steady_clock::now() - t0;
  ASSERT_TRUE(code.has_value()) << "still running 5 s after the signal";
  EXPECT_EQ(*code, 0) << camera.err();
  EXPECT_LT(took, 1s) << "took "
                      << std::chrono::duration_cast<std::chrono::milliseconds>(took).count()
                      << " ms";
  EXPECT_NE(camera.out().find("stopped by signal"), std::string::npos) << camera.out();
  for (const auto& f : shm) {
    EXPECT_FALSE(std::filesystem::exists(f)) << f << " left behind";
  }
}

TEST(ServiceStop, SigtermExitsZeroWithinOneSecondAndLeavesNoShm) { check_clean_stop(SIGTERM); }

TEST(ServiceStop, SigintExitsZeroWithinOneSecondAndLeavesNoShm) { check_clean_stop(SIGINT); }

}  // namespace
}  // namespace argus::test
