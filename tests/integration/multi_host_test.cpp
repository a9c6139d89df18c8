// The same services on more than one host without code change (issue 11): two network
// namespaces made by the test, joined by a veth pair, stand for two machines. The camera
// (vtest.avi, the surveillance_vtest configs) runs on host A; the surveillance tracker and the
// recorder on host B. Every process loads the LAN profile (argus_lan.xml: UDP on every
// interface) over UDP only, so nothing can take the shared-memory shortcut between the
// namespaces (they share /dev/shm). Discovery either by plain multicast over the veth, or
// through a Fast DDS discovery server on host A (ROS_DISCOVERY_SERVER, no multicast route at
// all). Checks: the camera waits for both subscribers across the link and publishes every
// frame, the recording on B is complete with every image and a track list per frame, nothing
// counted lost, and the image bytes really crossed the veth.
//
// The discovery-server variant missed in about 5 of 12 runs under ThreadSanitizer until
// NetnsPair waited for the veth to be operationally up: a recorder started before that
// announced only loopback locators (Fast DDS lists running interfaces once, at participant
// creation), so the server's replies never reached host B. 15 of 15 runs passed after.

#include <gtest/gtest.h>

#include "tests/support/domain.hpp"
#include "tests/support/netns.hpp"
#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

const std::string kDeploy = std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance_vtest";
const std::string kLanProfile = std::string(ARGUS_BIN_DIR) + "/../share/argus/profiles/argus_lan.xml";
constexpr int kFrames = 60;
constexpr uint64_t kImageBytes = 384 * 288;  // the camera publishes 384x288 mono8

void run_across_hosts(bool discovery_server) {
  std::unique_ptr<NetnsPair> hosts;
  try {
    hosts = std::make_unique<NetnsPair>(/*multicast=*/!discovery_server);
  } catch (const std::exception& e) {
    if (::geteuid() != 0) GTEST_SKIP() << e.what() << " (CI runs as root)";
    FAIL() << e.what();
  }
  DomainLease d;
  std::map<std::string, std::string> env{{"ARGUS_DDS_PROFILES", kLanProfile}};
  // The server is Fast DDS' own binary, with its shared-memory transport: stopped by SIGINT it
  // removes its /dev/shm segment, which the SIGKILL of ~Process (after a failed assertion
  // returns early) would leave behind. It stops before the namespaces go.
  struct Interrupt {
    void operator()(Process* p) const {
      p->signal(SIGINT);
      (void)p->wait(10s);
      delete p;
    }
  };
  std::unique_ptr<Process, Interrupt> server;
  if (discovery_server) {
    server.reset(new Process(
        ip_binary(), hosts->exec_args(0, "/usr/bin/fast-discovery-server",
                                      {"-i", "0", "-l", hosts->address(0), "-p", "11811"})));
    ASSERT_TRUE(eventually([&] { return server->out().find("Server is running") != std::string::npos; }, 10s))
        << server->out() << server->err();
    env["ROS_DISCOVERY_SERVER"] = hosts->address(0) + ":11811";
  }
  const std::vector<std::string> udp{"--domain", d.str(), "--set", "dds.participant_profile=argus_participant_udp"};
  const auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), udp.begin(), udp.end());
    return a;
  };
  const std::string file = temp_dir("argus_multi_host") + "/b.mcap";
  const uint64_t tx_before = hosts->tx_bytes(0);

  Process rec(ip_binary(),
              hosts->exec_args(1, binary_path("argus-record"),
                               with({"-o", file, "--topics", "camera/image", "camera/camera_info", "surveillance/tracks",
                                     "--set", "name=recorder"})),
              env);
  Process tracker(ip_binary(),
                  hosts->exec_args(1, binary_path("argus-surveillance"), with({"--config", kDeploy + "/surveillance.pbtxt"})),
                  env);
  ASSERT_TRUE(eventually([&] { return rec.err().find("recording to") != std::string::npos; }, 20s)) << rec.err();
  // The camera waits for its two subscribers (the tracker and the recorder, on the other host).
  Process cam(ip_binary(),
              hosts->exec_args(0, binary_path("argus-camera"),
                               with({"--config", kDeploy + "/camera.pbtxt", "--frames", std::to_string(kFrames),
                                     "--rate", "20"})),
              env);
  ASSERT_EQ(cam.wait(90s), 0) << cam.err() << cam.out() << "\nrecorder:\n" << rec.err() << "\ntracker:\n" << tracker.err();
  EXPECT_NE(cam.out().find("published " + std::to_string(kFrames) + " frames"), std::string::npos) << cam.out();
  // The last frames and track lists reach the recorder: read from its file as it is written
  // (chunks are flushed every 0.5 s), not waited for by a fixed time.
  const auto recorded = [&](const std::string& topic) -> int64_t {
    try {
      return bag_counts(file).topics[topic].messages;
    } catch (const std::exception&) {
      return 0;  // the first chunk is not written yet
    }
  };
  EXPECT_TRUE(eventually([&] { return recorded("camera/image") >= kFrames && recorded("surveillance/tracks") >= kFrames; },
                         30s))
      << "images " << recorded("camera/image") << ", track lists " << recorded("surveillance/tracks");
  const uint64_t tx = hosts->tx_bytes(0) - tx_before;
  tracker.signal(SIGINT);
  rec.signal(SIGINT);
  EXPECT_EQ(tracker.wait(30s), 0) << tracker.err();
  ASSERT_EQ(rec.wait(30s), 0) << rec.err();

  const auto bag = bag_counts(file);
  EXPECT_TRUE(bag.complete) << bag.json;
  auto topics = bag.topics;
  EXPECT_EQ(topics["camera/image"].messages, kFrames) << bag.json;
  EXPECT_EQ(topics["surveillance/tracks"].messages, kFrames) << bag.json;  // one track list per frame, made on B
  EXPECT_EQ(topics["camera/image"].lost, 0) << bag.json;
  EXPECT_EQ(topics["surveillance/tracks"].lost, 0) << bag.json;
  // The images went over the link twice (to the tracker and to the recorder).
  EXPECT_GT(tx, 2 * kFrames * kImageBytes) << "bytes host A sent over the veth";
  std::printf("across hosts (%s): %d frames, %.1f MB sent by host A over the veth (%.2fx the images' bytes)\n",
              discovery_server ? "discovery server" : "multicast", kFrames, static_cast<double>(tx) / 1e6,
              static_cast<double>(tx) / static_cast<double>(kFrames * kImageBytes));
}

TEST(MultiHost, CameraOnOneHostFeedsTrackerAndRecorderOnAnotherWithMulticastDiscovery) { run_across_hosts(false); }

TEST(MultiHost, CameraOnOneHostFeedsTrackerAndRecorderOnAnotherThroughADiscoveryServer) { run_across_hosts(true); }

}  // namespace
}  // namespace argus::test
