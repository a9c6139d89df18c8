// kill -9 of services inside the scenarios while they run (issue 11), over real DDS:
//   - with a restart policy (surveillance_vtest in real time: camera -> tracker -> recorder):
//     the tracker killed in the middle of the video is noticed, restarted, tracks again, and
//     the run goes on to the end of the video; the recorder's accounting holds for the camera's
//     images (stored + counted losses = published, the camera's own count);
//   - as deployed (every service of every scenario in turn): required, not restarted (a
//     lockstep service cannot be replaced in the middle of a step sequence without changing
//     the result): the run ends at once with the killed process' code, and the recording up to
//     then is readable.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <ostream>
#include <regex>
#include <thread>

#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

TEST(Faults, TrackerKilledInTheRealTimeScenarioIsRestartedAndTheRunGoesOn) {
  // The scenario's manifest with a restart policy for the tracker.
  std::string manifest = deployed_manifest("surveillance_vtest");
  const std::string tracker_config =
      "config: \"" + std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance_vtest/surveillance.pbtxt\"";
  ASSERT_NE(manifest.find(tracker_config), std::string::npos) << manifest;
  manifest.insert(manifest.find(tracker_config) + tracker_config.size(),
                  "\n  restart { policy: ON_FAILURE max_restarts: 3 backoff_s: 0.2 }");
  Scenario s(write_temp_file("launch.pbtxt", manifest), {"--arg", "camera_vtest=--frames=300"});
  ASSERT_TRUE(s.wait_ready(60s)) << s.output();
  const auto tracker = s.pid_of("surveillance");
  ASSERT_TRUE(tracker);
  std::this_thread::sleep_for(8s);  // 80 of the 300 frames at 10 Hz
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(*tracker, SIGKILL), 0);
  ASSERT_TRUE(s.wait_for_output("surveillance exited (killed by SIGKILL); restart 1/3", 5s)) << s.output();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1500ms) << "the crash was noticed too late";
  ASSERT_TRUE(s.wait_for_output("surveillance ready", 30s, 2)) << s.output();
  EXPECT_NE(*s.pid_of("surveillance"), *tracker);
  ASSERT_EQ(s.wait_exit(120s), 0) << s.output();  // the camera ends the run at the 300th frame
  s.expect_clean();
  const std::string out = s.output();
  EXPECT_NE(out.find("surveillance: exit code 0, restarted 1 times"), std::string::npos) << out;

  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("argus-camera: published (\\d+) frames"))) << out;
  const int64_t published = std::stoll(m[1]);
  EXPECT_EQ(published, 300);
  const std::string rec = find_file(s.run_dir(), "surveillance_vtest.mcap");
  ASSERT_FALSE(rec.empty()) << out;
  const auto bag = bag_counts(rec);
  EXPECT_TRUE(bag.complete) << bag.json;
  const auto [images, images_lost] = bag.topics.at("camera/image");
  EXPECT_GE(images_lost, 0);
  EXPECT_EQ(images + images_lost, published) << "stored " << images << " + lost " << images_lost;
  // Tracks from both tracker instances: the restarted one tracked the rest of the video.
  const auto [tracks, tracks_lost] = bag.topics.at("surveillance/tracks");
  EXPECT_GT(tracks, 200) << "track lists stored (" << tracks_lost << " counted lost)";
  std::printf("tracker killed at frame ~80: images published %ld, stored %ld, lost %ld; track lists stored %ld\n",
              static_cast<long>(published), static_cast<long>(images), static_cast<long>(images_lost),
              static_cast<long>(tracks));
}

// Every service of every scenario killed in turn. The policy of these manifests: every process
// is required and none restarts (a lockstep service cannot be replaced mid-sequence without
// changing the result; the restart policy itself is tested above), so the kill must be noticed
// at once, the run must end with the killed process' code, the others must stop cleanly, and
// the recording must be readable: complete, or, when the recorder itself was killed,
// recoverable with `argus bag recover`.
struct KillCase {
  std::string scenario, process;
  std::vector<std::string> args;
};
void PrintTo(const KillCase& c, std::ostream* os) { *os << c.scenario << "/" << c.process; }

class KillEachService : public ::testing::TestWithParam<KillCase> {};

// True once the scenario's recording holds `messages` readable on disk (the recorder flushes
// its chunks every 0.5 s; `argus bag info` reads a file still being written): data flows.
// (Not through a participant of the test: the test process would keep the killed process'
// shared-memory port mapped, and the launcher rightly leaves a file in use in place.)
bool wait_until_recorded(const Scenario& s, const std::string& file, int64_t messages,
                         std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (const std::string path = find_file(s.run_dir(), file); !path.empty()) {
      try {
        int64_t n = 0;
        for (const auto& [topic, t] : bag_counts(path).topics) n += t.messages;
        if (n >= messages) return true;
      } catch (const std::exception&) {
        // not yet an MCAP file (its header is written with the first flush)
      }
    }
    std::this_thread::sleep_for(300ms);
  }
  return false;
}

TEST_P(KillEachService, IsNoticedAtOnceAndTheRunEndsWithItsCodeAndAReadableRecording) {
  const KillCase& c = GetParam();
  Scenario s(std::string(ARGUS_SOURCE_DIR) + "/deploy/" + c.scenario + "/launch.pbtxt", c.args);
  ASSERT_TRUE(s.wait_ready(90s)) << s.output();
  // Kill it while data flows: once 60 messages are recorded.
  ASSERT_TRUE(wait_until_recorded(s, c.scenario + ".mcap", 60, 60s)) << s.output();
  const auto pid = s.pid_of(c.process);
  ASSERT_TRUE(pid) << s.output();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(*pid, SIGKILL), 0);
  const auto code = s.wait_exit(60s);
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(code, 128 + SIGKILL) << s.output();
  EXPECT_LT(took, 15s) << "the run did not end soon enough";
  EXPECT_NE(s.output().find(c.process + " exited (killed by SIGKILL)"), std::string::npos) << s.output();
  s.expect_clean();

  std::string rec = find_file(s.run_dir(), c.scenario + ".mcap");
  ASSERT_FALSE(rec.empty()) << s.output();
  if (c.process == "recorder") {
    EXPECT_FALSE(bag_counts(rec).complete);
    const std::string fixed = rec + ".recovered.mcap";
    Process recover(binary_path("argus"), {"bag", "recover", rec, "-o", fixed});
    ASSERT_EQ(recover.wait(60s), 0) << recover.err();
    rec = fixed;
  }
  const auto bag = bag_counts(rec);
  EXPECT_TRUE(bag.complete) << bag.json;
  int64_t stored = 0;
  for (const auto& [topic, t] : bag.topics) stored += t.messages;
  EXPECT_GE(stored, 60) << bag.json;
  std::printf("%s: %s killed, run ended in %.1f s with %d, %ld messages readable\n", c.scenario.c_str(),
              c.process.c_str(), std::chrono::duration<double>(took).count(), code.value_or(-1),
              static_cast<long>(stored));
}

INSTANTIATE_TEST_SUITE_P(
    Faults, KillEachService,
    ::testing::Values(KillCase{"surveillance_vtest", "camera_vtest", {"--arg", "camera_vtest=--frames=300"}},
                      KillCase{"surveillance_vtest", "recorder", {"--arg", "camera_vtest=--frames=300"}},
                      KillCase{"surveillance", "dynamics", {}}, KillCase{"surveillance", "camera_plaza", {}},
                      KillCase{"surveillance", "camera_head", {}}, KillCase{"surveillance", "surveillance", {}},
                      KillCase{"surveillance", "gaze", {}}, KillCase{"surveillance", "recorder", {}},
                      KillCase{"uav_mission", "dynamics", {}}, KillCase{"uav_mission", "camera_uav", {}},
                      KillCase{"uav_mission", "nav", {}},
                      KillCase{"uav_mission", "recorder", {}}),
    [](const ::testing::TestParamInfo<KillCase>& i) { return i.param.scenario + "_" + i.param.process; });

}  // namespace
}  // namespace argus::test
