// DDS Security (issue 11), over real DDS between real processes, with a keystore made by
// deploy/security/make_keystore.sh (builtin PKI-DH, Access-Permissions, AES-GCM-GMAC; the
// governance encrypts discovery, liveliness, RTPS messages and every topic's data):
//   - a marker written into the pixels of the images reaches the recording, but appears
//     neither in /dev/shm nor in any UDP datagram on the loopback interface; the same run
//     without security shows it in both places (so the watch can see it);
//   - a participant with a certificate of another CA, an unsecured participant and a
//     participant whose permissions do not cover the topic receive nothing, while the
//     rightful identity receives the images;
//   - a tampered governance file, a foreign certificate and a missing identity stop start-up
//     with an error naming the file;
//   - the UAV mission runs encrypted and reaches its goal;
//   - the surveillance scenario runs encrypted and gives the same head commands, gaze statuses
//     and track lists, byte for byte, as without;
//   - the match guard reports, counts and re-creates a writer that never matches a discovered
//     reader.
//
// Secure scenarios: Fast DDS 2.9.1 crosses the handshake endpoints of participants discovered
// at the same moment on different receive threads, and such a pair stays deaf for the run
// (common/dds/security.hpp, single_port_secure_discovery, which gives secure participants one
// metatraffic port): surveillance 9 of 15 runs completed without it, 61 of 65 with it (issue 11).
// The stalls left (issue 22: 3 of 78 encrypted runs, argus-surveillance silent at t = 0) were
// not a security fault: the plaza camera did not wait for its subscribers before READY, so the
// lockstep master could start while the tracker's reader was still being matched (a secure
// match takes longer), and frame 0 went to nobody but the recorder. The same stall happened once
// without security. deploy/surveillance's cameras now wait (wait_for_subscribers): 50 of 50 encrypted runs
// completed since, identical to the plain run.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "argus/msg/sensorPubSubTypes.h"
#include "common/core/error.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "tests/support/domain.hpp"
#include "tests/support/leak_watch.hpp"
#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"
#include "tests/support/secure_fixture.hpp"

namespace argus::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kProfiles = std::string(ARGUS_SOURCE_DIR) + "/deploy/profiles/argus_default.xml";
const std::string& kMarker = kLeakMarker;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

class Security : public ::testing::Test {
 protected:
  // One keystore for the suite (every scenario identity, plus the test's own ones), one of
  // another CA, and a folder of images whose pixels spell the marker.
  static void SetUpTestSuite() {
    keystore_ = new std::string(temp_dir("argus_keystore") + "/ks");
    foreign_ = new std::string(temp_dir("argus_keystore_foreign") + "/ks");
    make_keystore({*keystore_});
    make_keystore({*keystore_, "camera"});
    make_keystore({*keystore_, "--only-topics", "system/status", "outsider"});
    make_keystore({*foreign_, "test", "camera"});
    images_ = new std::string(marker_image_folder(64, 48, 3));
  }
  static void TearDownTestSuite() {
    delete keystore_;
    delete foreign_;
    delete images_;
  }

  // argus-camera publishing the marker images on camera/image at 30 Hz.
  static std::vector<std::string> camera_args(const DomainLease& d, const std::string& profile,
                                              const std::vector<std::string>& more = {}) {
    std::vector<std::string> a{"--domain", d.str(), "--set", "source=folder:" + *images_, "--set", "loop=true",
                               "--rate", "30", "--set", "name=camera", "--set",
                               "dds.participant_profile=" + profile};
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }

  static dds::ParticipantOptions participant(const DomainLease& d, const std::string& keystore,
                                             const std::string& identity) {
    dds::ParticipantOptions o;
    o.domain_id = d.id();
    o.profiles_file = kProfiles;
    o.name = identity;
    o.security_keystore = keystore;
    o.security_identity = identity;
    return o;
  }

  // Images received on camera/image within `window`; with `after_match`, the window opens once
  // the reader has matched the camera (the secure handshake takes its time on a loaded machine).
  static size_t images_received(dds::Participant& p, std::chrono::milliseconds window, bool after_match = false) {
    dds::Reader<msg::ImagePubSubType> reader(p, topics::kCameraImage, qos::kImageStream, dds::ReaderOptions{64});
    if (after_match && !reader.wait_for_matched(1, 60s)) return 0;
    size_t n = 0;
    msg::Image m;
    const auto end = std::chrono::steady_clock::now() + window;
    while (std::chrono::steady_clock::now() < end) {
      if (reader.take(m, nullptr, 50ms)) ++n;
    }
    return n;
  }

  struct LeakRun {
    uint64_t udp_packets = 0, udp_hits = 0, shm_scans = 0, shm_hits = 0;
    std::string shm_file;
    size_t recorded = 0, recorded_with_marker = 0;
  };

  // argus-camera -> argus-record for 60 frames, watched by a LeakWatch.
  static LeakRun leak_run(bool secure, const std::string& profile) {
    LeakRun r;
    DomainLease d;
    const std::string file = temp_dir("argus_leak") + "/leak.mcap";
    const auto env = [&](const std::string& id) {
      return secure ? secure_env(*keystore_, id) : std::map<std::string, std::string>{};
    };
    LeakWatch watch(kMarker, d.id());
    Process rec(binary_path("argus-record"),
                {"--domain", d.str(), "-o", file, "--topics", topics::kCameraImage, "--set", "name=recorder",
                 "--set", "dds.participant_profile=" + profile},
                env("recorder"));
    watch.watch_process(rec.pid());
    EXPECT_TRUE(eventually([&] { return rec.err().find("recording to") != std::string::npos; }, 20s)) << rec.err();
    Process cam(binary_path("argus-camera"),
                camera_args(d, profile, {"--frames", "60", "--wait-subscribers", "1"}), env("camera"));
    watch.watch_process(cam.pid());
    EXPECT_EQ(cam.wait(60s), 0) << cam.err();
    std::this_thread::sleep_for(300ms);
    rec.signal(SIGINT);
    EXPECT_EQ(rec.wait(30s), 0) << rec.err();
    r.udp_packets = watch.udp_packets();
    r.udp_hits = watch.udp_hits();
    r.shm_scans = watch.shm_scans();
    r.shm_hits = watch.shm_hits();
    r.shm_file = watch.shm_hit_file();
    for (const auto& p : recorded_payloads(file, topics::kCameraImage)) {
      ++r.recorded;
      if (std::search(p.begin(), p.end(), kMarker.begin(), kMarker.end()) != p.end()) ++r.recorded_with_marker;
    }
    std::printf("leak run (%s, %s): %zu images recorded (%zu with the marker), %lu UDP datagrams "
                "(%lu with the marker), %lu scans of /dev/shm (%lu files with the marker%s%s)\n",
                secure ? "secure" : "plain", profile.c_str(), r.recorded, r.recorded_with_marker,
                static_cast<unsigned long>(r.udp_packets), static_cast<unsigned long>(r.udp_hits),
                static_cast<unsigned long>(r.shm_scans), static_cast<unsigned long>(r.shm_hits),
                r.shm_file.empty() ? "" : ", last ", r.shm_file.c_str());
    return r;
  }

  static std::string* keystore_;
  static std::string* foreign_;
  static std::string* images_;
};

std::string* Security::keystore_ = nullptr;
std::string* Security::foreign_ = nullptr;
std::string* Security::images_ = nullptr;

bool is_root() { return ::geteuid() == 0; }

TEST_F(Security, TheMarkerOfTheImagesIsRecordedButNeitherInSharedMemoryNorOnTheWire) {
  if (!is_root()) GTEST_SKIP() << "the loopback packet capture needs root (CI runs as root)";
  for (const std::string profile : {"argus_participant", "argus_participant_udp"}) {
    SCOPED_TRACE(profile);
    const LeakRun s = leak_run(true, profile);
    EXPECT_EQ(s.recorded, 60u);
    EXPECT_EQ(s.recorded_with_marker, s.recorded);  // the plain text reached the recorder
    EXPECT_GT(s.udp_packets, 20u);                  // secure discovery and (UDP profile) data crossed lo
    // The watch read /dev/shm many times while the images flowed (each scan reads every segment:
    // fewer under a sanitizer, 3 measured under ThreadSanitizer).
    EXPECT_GT(s.shm_scans, kSanitizerSlowdown > 1 ? 2u : 10u);
    EXPECT_EQ(s.udp_hits, 0u);
    EXPECT_EQ(s.shm_hits, 0u) << "marker in /dev/shm/" << s.shm_file;
  }
  // Without security the watch sees it: in shared memory on the default profile, in the UDP
  // datagrams on the UDP-only one.
  const LeakRun plain_shm = leak_run(false, "argus_participant");
  EXPECT_EQ(plain_shm.recorded, 60u);
  EXPECT_GT(plain_shm.shm_hits, 0u);
  const LeakRun plain_udp = leak_run(false, "argus_participant_udp");
  EXPECT_EQ(plain_udp.recorded, 60u);
  EXPECT_GT(plain_udp.udp_hits, 30u);
}

TEST_F(Security, ForeignUnsecuredAndUnpermittedParticipantsReceiveNothing) {
  DomainLease d;
  auto env = secure_env(*keystore_, "camera");
  if (const char* asan = std::getenv("ASAN_OPTIONS")) {
    // Under ASan: full allocation stacks, so that the suppression of Fast DDS' leak on a failed
    // handshake (tests/sanitizer/lsan.supp) can match its frames.
    env["ASAN_OPTIONS"] = std::string(asan) + ":fast_unwind_on_malloc=0";
  }
  Process cam(binary_path("argus-camera"), camera_args(d, "argus_participant"), env);
  // The rightful identity receives (the camera runs and the reader works).
  {
    dds::Participant rightful(participant(d, *keystore_, "test"));
    EXPECT_GT(images_received(rightful, 4s, true), 10u) << cam.err();
  }
  {
    dds::Participant foreign(participant(d, *foreign_, "test"));  // self-consistent, another CA
    EXPECT_EQ(images_received(foreign, 3s), 0u);
  }
  {
    dds::ParticipantOptions o = participant(d, "", "test");
    dds::Participant unsecured(o);
    EXPECT_EQ(images_received(unsecured, 3s), 0u);
  }
  {
    // Authenticated, but its permissions cover system/status only: Access-Permissions refuses
    // the reader before it exists.
    dds::Participant outsider(participant(d, *keystore_, "outsider"));
    size_t received = 0;
    bool refused = false;
    try {
      received = images_received(outsider, 3s);
    } catch (const Error& e) {
      refused = true;
    }
    EXPECT_TRUE(refused);
    EXPECT_EQ(received, 0u);
  }
  EXPECT_TRUE(cam.running()) << cam.err();
  cam.signal(SIGINT);
  EXPECT_EQ(cam.wait(20s), 0) << cam.err();
}

TEST_F(Security, ATamperedGovernanceAForeignCertificateOrAMissingIdentityStopStartUpWithAClearError) {
  DomainLease d;
  const std::string ks = temp_dir("argus_keystore_tampered") + "/ks";
  fs::copy(*keystore_, ks, fs::copy_options::recursive);
  const auto start = [&](const std::string& identity) {
    Process cam(binary_path("argus-camera"), camera_args(d, "argus_participant", {"--frames", "5"}),
                secure_env(ks, identity));
    EXPECT_EQ(cam.wait(30s), 2) << cam.err();  // a usage error: nothing was published
    return cam.err();
  };
  // Governance: data no longer encrypted, signature left as it was.
  const std::string gov = ks + "/public/governance.p7s";
  std::string text = read_file(gov);
  const std::string from = "<data_protection_kind>ENCRYPT", to = "<data_protection_kind>NONE";
  ASSERT_NE(text.find(from), std::string::npos);
  write_file(gov, text.replace(text.find(from), from.size(), to));
  std::string err = start("camera");
  EXPECT_NE(err.find("signature of governance " + gov), std::string::npos) << err;
  EXPECT_NE(err.find("does not verify"), std::string::npos) << err;
  fs::copy_file(*keystore_ + "/public/governance.p7s", gov, fs::copy_options::overwrite_existing);

  // A certificate (and its key) from another keystore put in place of the camera's.
  for (const char* f : {"cert.pem", "key.pem"}) {
    fs::copy_file(*foreign_ + "/identities/camera/" + f, ks + "/identities/camera/" + f,
                  fs::copy_options::overwrite_existing);
  }
  err = start("camera");
  EXPECT_NE(err.find("identity certificate " + ks + "/identities/camera/cert.pem"), std::string::npos) << err;
  EXPECT_NE(err.find("does not verify against the keystore's CA"), std::string::npos) << err;

  // An identity the keystore does not have: the error says how to add it.
  err = start("nobody");
  EXPECT_NE(err.find("has no identity 'nobody': add it with deploy/security/make_keystore.sh"), std::string::npos)
      << err;

  // The launcher checks every identity of a manifest before starting anything.
  Process check(binary_path("argus"), {"launch", std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance/launch.pbtxt",
                                       "--keystore", *foreign_, "--check"});
  EXPECT_EQ(check.wait(30s), 2);
  EXPECT_NE(check.err().find("lacks the identities launch"), std::string::npos) << check.err();
}

TEST_F(Security, TheSurveillanceScenarioRunsEncryptedWithTheSameHeadCommands) {
  const std::string manifest = std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance/launch.pbtxt";
  const auto run = [&](const std::vector<std::string>& args) {
    Scenario s(manifest, args);
    EXPECT_EQ(s.wait_exit(300s), 0) << s.output();
    s.expect_clean();
    return find_file(s.run_dir(), "surveillance.mcap");
  };
  const std::string secure = run({"--keystore", *keystore_});
  const std::string plain = run({});
  ASSERT_FALSE(secure.empty());
  ASSERT_FALSE(plain.empty());
  for (const char* topic : {topics::kHeadCommand, topics::kGazeStatus, topics::kSurveillanceTracks}) {
    const auto a = recorded_payloads(secure, topic), b = recorded_payloads(plain, topic);
    EXPECT_GT(a.size(), 200u) << topic;
    EXPECT_TRUE(a == b) << topic << " differs with security (" << a.size() << " vs " << b.size() << ")";
  }
}

// The match guard (common/dds/match_watch.hpp, participant.cpp): a secure writer that knows a
// compatible reader but never matches it is reported with both GUIDs, counted, and re-created
// while it has written nothing, at most three times. Made to happen with a deadline that the
// reader asks and the writer does not offer: a policy the guard does not look at (argus
// profiles set none), so the pair is "compatible" to it and yet DDS never matches it, as when
// Fast DDS loses a pair's key material.
TEST_F(Security, AWriterThatNeverMatchesADiscoveredReaderIsReportedCountedAndRecreatedWhileUnused) {
  DomainLease d;
  dds::ParticipantOptions wo = participant(d, *keystore_, "test");
  wo.secure_match_timeout_s = 0.5;
  dds::Participant pub(wo);
  dds::Participant sub(participant(d, *keystore_, "camera"));
  const std::string topic = unique_name("guard") + "/image";
  dds::Reader<msg::ImagePubSubType> reader(sub, topic, qos::kLossless);
  eprosima::fastdds::dds::DataReaderQos rq = reader.native()->get_qos();
  rq.deadline().period = eprosima::fastrtps::Duration_t(1, 0);  // the writer offers none (infinite)
  ASSERT_EQ(reader.native()->set_qos(rq), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  dds::Writer<msg::ImagePubSubType> writer(pub, topic, qos::kLossless);
  // Three re-creations, each after 0.5 s without a match, then the fourth report only counts.
  ASSERT_TRUE(eventually([&] { return pub.match_faults() >= 4; }, 60s))
      << pub.match_faults() << " faults, " << pub.endpoints_recreated() << " re-created";
  EXPECT_EQ(pub.endpoints_recreated(), 3u);
  EXPECT_EQ(writer.matched(), 0);
  EXPECT_GE(pub.unmatched_pairs(), 1u);
  // The re-created writer is the writer: it still writes (to nobody here) without a crash.
  EXPECT_TRUE(writer.write(msg::Image{}));
}

TEST_F(Security, TheUavMissionRunsEncrypted) {
  Scenario s(std::string(ARGUS_SOURCE_DIR) + "/deploy/uav_mission/launch.pbtxt", {"--keystore", *keystore_});
  ASSERT_EQ(s.wait_exit(300s), 0) << s.output();
  s.expect_clean();
  const std::string rec = find_file(s.run_dir(), "uav_mission.mcap");
  ASSERT_FALSE(rec.empty()) << s.output();
  Process report(binary_path("argus"), {"report", "mission", rec, "-o", temp_dir() + "/mission.png"});
  ASSERT_EQ(report.wait(60s), 0) << report.err();
  EXPECT_EQ(report.out().rfind("result: reached\n", 0), 0u) << report.out();
  EXPECT_LT(report_value(report.out(), "landing_error_m"), 1.0) << report.out();
}

}  // namespace
}  // namespace argus::test
