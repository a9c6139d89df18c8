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

#include <algorithm>

#include "tests/support/domain.hpp"
#include "tests/support/leak_watch.hpp"
#include "tests/support/netns.hpp"
#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"
#include "tests/support/secure_fixture.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

const std::string kDeploy = std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance_vtest";
const std::string kLanProfile = std::string(ARGUS_BIN_DIR) + "/../share/argus/profiles/argus_lan.xml";
constexpr int kFrames = 60;
constexpr uint64_t kImageBytes = 384 * 288;  // the camera publishes 384x288 mono8

enum class Discovery { kMulticast, kServer, kSecurePeers };

struct HostRun {
  bool skipped = false;                                                // not root: no namespaces
  uint64_t udp_packets = 0, udp_bytes = 0, udp_with_marker = 0;       // host A's veth (marker runs)
  size_t images_with_marker = 0;                   // in the recording on host B
};

// `marker`: the camera plays the marker image instead of vtest.avi, and a packet capture on host
// A's veth looks for it in every datagram of the run's domain.
HostRun run_across_hosts(Discovery discovery, bool marker = false) {
  HostRun result;
  const bool discovery_server = discovery == Discovery::kServer;
  std::unique_ptr<NetnsPair> hosts;
  try {
    // Secure peers find each other by unicast alone: no multicast route, as for the server.
    hosts = std::make_unique<NetnsPair>(/*multicast=*/discovery == Discovery::kMulticast);
  } catch (const std::exception& e) {
    if (::geteuid() != 0) {
      result.skipped = true;
    } else {
      ADD_FAILURE() << e.what();
    }
    return result;
  }
  DomainLease d;
  std::map<std::string, std::string> env{{"ARGUS_DDS_PROFILES", kLanProfile}};
  // Secure: a keystore of the three identities, and each host names the other (and itself:
  // the same environment on both) in ARGUS_DDS_PEERS, as README's steps say.
  std::string keystore;
  if (discovery == Discovery::kSecurePeers) {
    keystore = temp_dir("argus_keystore") + "/ks";
    make_keystore({keystore, "camera_vtest", "surveillance", "recorder"});
    env["ARGUS_SECURITY_KEYSTORE"] = keystore;
    env["ARGUS_DDS_PEERS"] = hosts->address(0) + "," + hosts->address(1);
  }
  const auto env_of = [&](const std::string& identity) {
    auto e = env;
    if (!keystore.empty()) e.merge(secure_env(keystore, identity));
    return e;
  };
  std::unique_ptr<LeakWatch> watch;
  if (marker) watch = std::make_unique<LeakWatch>(kLeakMarker, d.id(), hosts->veth(0), hosts->name(0));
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
    if (!eventually([&] { return server->out().find("Server is running") != std::string::npos; }, 10s)) {
      ADD_FAILURE() << server->out() << server->err();
      return result;
    }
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
              env_of("recorder"));
  Process tracker(ip_binary(),
                  hosts->exec_args(1, binary_path("argus-surveillance"), with({"--config", kDeploy + "/surveillance.pbtxt"})),
                  env_of("surveillance"));
  if (!eventually([&] { return rec.err().find("recording to") != std::string::npos; }, 20s)) {
    ADD_FAILURE() << rec.err();
    return result;
  }
  // The camera waits for its two subscribers (the tracker and the recorder, on the other host).
  std::vector<std::string> cam_args{"--config", kDeploy + "/camera.pbtxt", "--frames", std::to_string(kFrames),
                                    "--rate", "20"};
  if (marker) cam_args.insert(cam_args.end(), {"--set", "source=folder:" + marker_image_folder(384, 288, 1), "--set", "loop=true"});
  Process cam(ip_binary(), hosts->exec_args(0, binary_path("argus-camera"), with(cam_args)), env_of("camera_vtest"));
  const auto cam_exit = cam.wait(90s);
  if (cam_exit != 0) {
    ADD_FAILURE() << "camera: " << cam_exit.value_or(-1) << "\n"
                  << cam.err() << cam.out() << "\nrecorder:\n" << rec.err() << "\ntracker:\n" << tracker.err();
    return result;
  }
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
  if (rec.wait(30s) != 0) {
    ADD_FAILURE() << rec.err();
    return result;
  }
  if (watch) {
    result.udp_packets = watch->udp_packets();
    result.udp_bytes = watch->udp_bytes();
    result.udp_with_marker = watch->udp_hits();
    watch.reset();
  }

  const auto bag = bag_counts(file);
  EXPECT_TRUE(bag.complete) << bag.json;
  auto topics = bag.topics;
  EXPECT_EQ(topics["camera/image"].messages, kFrames) << bag.json;
  EXPECT_EQ(topics["surveillance/tracks"].messages, kFrames) << bag.json;  // one track list per frame, made on B
  EXPECT_EQ(topics["camera/image"].lost, 0) << bag.json;
  EXPECT_EQ(topics["surveillance/tracks"].lost, 0) << bag.json;
  // The images went over the link twice (to the tracker and to the recorder).
  EXPECT_GT(tx, 2 * kFrames * kImageBytes) << "bytes host A sent over the veth";
  if (marker) {
    for (const auto& payload : recorded_payloads(file, "camera/image")) {
      if (std::search(payload.begin(), payload.end(), kLeakMarker.begin(), kLeakMarker.end()) != payload.end()) {
        ++result.images_with_marker;
      }
    }
  }
  const char* how = discovery == Discovery::kServer ? "discovery server"
                    : discovery == Discovery::kSecurePeers ? "DDS Security, peers named" : "multicast";
  std::printf("across hosts (%s%s): %d frames, %.1f MB sent by host A over the veth (%.2fx the images' bytes)",
              how, marker ? ", marker images" : "", kFrames, static_cast<double>(tx) / 1e6,
              static_cast<double>(tx) / static_cast<double>(kFrames * kImageBytes));
  if (marker) {
    std::printf("; %lu UDP packets (%.1f MB) of the domain on the veth, %lu with the marker; %zu recorded images with it",
                static_cast<unsigned long>(result.udp_packets), static_cast<double>(result.udp_bytes) / 1e6,
                static_cast<unsigned long>(result.udp_with_marker), result.images_with_marker);
  }
  std::printf("\n");
  return result;
}

TEST(MultiHost, CameraOnOneHostFeedsTrackerAndRecorderOnAnotherWithMulticastDiscovery) {
  if (run_across_hosts(Discovery::kMulticast).skipped) GTEST_SKIP() << "network namespaces need root (CI runs as root)";
}

TEST(MultiHost, CameraOnOneHostFeedsTrackerAndRecorderOnAnotherThroughADiscoveryServer) {
  if (run_across_hosts(Discovery::kServer).skipped) GTEST_SKIP() << "network namespaces need root (CI runs as root)";
}

// DDS Security across hosts (issue 22 §3): the secure participants find the other host through
// the peers named in ARGUS_DDS_PEERS (no multicast route at all), everything arrives, and the
// marker in the images' pixels is in no datagram on the link. The same run without security
// shows it there, so the capture can see it.
TEST(MultiHost, EncryptedAcrossHostsWithThePeersNamedAndTheMarkerNeverOnTheLink) {
  const HostRun secure = run_across_hosts(Discovery::kSecurePeers, /*marker=*/true);
  if (secure.skipped) GTEST_SKIP() << "network namespaces need root (CI runs as root)";
  if (::testing::Test::HasFailure()) return;
  EXPECT_EQ(secure.images_with_marker, static_cast<size_t>(kFrames));  // plain text at the recorder
  EXPECT_GT(secure.udp_bytes, 2 * kFrames * kImageBytes);             // both copies of the images crossed
  EXPECT_EQ(secure.udp_with_marker, 0u);
  const HostRun plain = run_across_hosts(Discovery::kMulticast, /*marker=*/true);
  EXPECT_GT(plain.udp_with_marker, static_cast<uint64_t>(kFrames));
}

}  // namespace
}  // namespace argus::test
