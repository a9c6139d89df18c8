// Slow subscriber under a message storm (issue 11), real DDS between real processes:
// argus-camera publishes 320x240 images as fast as it can for 12 s; an argus-image-probe that
// needs 20 ms per image cannot keep up. Neither process' memory grows without bound (resident
// memory sampled from /proc: under 10 % growth from 4 s to the end), the publisher is not held
// back by the slow reader (keep-last QoS), and what the probe could not take is counted
// (dropped from its queue or lost on the wire), not silently gone: received + dropped + lost
// is at least 90 % of what was published (the rest was in flight at the stop).

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

// VmRSS of `pid` in kB (0 if gone).
long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

TEST(Load, ASlowSubscriberUnderAStormStaysBoundedAndCountsWhatItMissed) {
  DomainLease d;
  const std::string topic = unique_name("storm") + "/image";
  Process probe(binary_path("argus-image-probe"),
                {"--domain", d.str(), "--topic", topic, "--print-every", "0", "--set", "process_delay_ms=20",
                 "--set", "queue_capacity=16"});
  ASSERT_TRUE(eventually([&] { return probe.err().find("listening on") != std::string::npos; }, 20s)) << probe.err();
  Process cam(binary_path("argus-camera"), {"--domain", d.str(), "--topic", topic, "--rate", "0", "--wait-subscribers",
                                            "1"});
  ASSERT_TRUE(eventually([&] { return cam.err().find("publishing on") != std::string::npos; }, 20s)) << cam.err();
  std::this_thread::sleep_for(4s);
  const long cam_early = rss_kb(cam.pid()), probe_early = rss_kb(probe.pid());
  std::this_thread::sleep_for(8s);
  const long cam_late = rss_kb(cam.pid()), probe_late = rss_kb(probe.pid());
  cam.signal(SIGINT);
  ASSERT_EQ(cam.wait(20s), 0) << cam.err();
  std::this_thread::sleep_for(500ms);
  probe.signal(SIGINT);
  ASSERT_EQ(probe.wait(20s), 0) << probe.err();

  std::smatch m;
  const std::string cam_out = cam.out() + cam.err();
  ASSERT_TRUE(std::regex_search(cam_out, m, std::regex("published (\\d+) frames"))) << cam_out;
  const long published = std::stol(m[1]);
  const std::string probe_out = probe.out();
  ASSERT_TRUE(std::regex_search(probe_out, m,
                                std::regex("received (\\d+) images.*, (\\d+) dropped, (\\d+) lost, (\\d+) invalid")))
      << probe_out;
  const long received = std::stol(m[1]), dropped = std::stol(m[2]), lost = std::stol(m[3]);
  std::printf("storm: published %ld in ~12 s, probe received %ld, dropped %ld, lost %ld; RSS kB camera %ld -> %ld, "
              "probe %ld -> %ld\n",
              published, received, dropped, lost, cam_early, cam_late, probe_early, probe_late);
  EXPECT_LT(received, 12000 / 20 + 50);  // 20 ms per image
  // The publisher went on faster than the reader could take (keep-last QoS does not block it),
  // and what the reader missed is counted: all but the last few in flight are accounted for.
  EXPECT_GT(dropped + lost, 0) << "losses are not counted";
  EXPECT_GE(received + dropped + lost, published * 9 / 10) << "images neither received nor counted";
  EXPECT_LT(cam_late, cam_early * 11 / 10) << "camera memory grew";
  EXPECT_LT(probe_late, probe_early * 11 / 10) << "probe memory grew";
}

}  // namespace
}  // namespace argus::test
