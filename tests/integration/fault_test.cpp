// kill -9 of services inside the scenarios while they run (issue 11), over real DDS:
//   - real time (surveillance_vtest: camera -> tracker -> recorder): the tracker killed in the
//     middle of the video is noticed, restarted per its policy, tracks again, and the run goes
//     on to the end of the video; the recorder's accounting holds for the camera's images
//     (stored + counted losses = published, the camera's own count);
//   - lockstep (uav_mission): a lockstep service cannot be replaced in the middle of a step
//     sequence without changing the result, so a killed one is required and not restarted: the
//     run ends at once with its name and signal, and the recording up to then is readable.

#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <iterator>
#include <regex>

#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

TEST(Faults, TrackerKilledInTheRealTimeScenarioIsRestartedAndTheRunGoesOn) {
  // The scenario's manifest with a restart policy for the tracker (configs made absolute).
  const std::string dir = std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance_vtest/";
  std::ifstream in(dir + "launch.pbtxt");
  std::string manifest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string cfg : {"surveillance.pbtxt", "camera.pbtxt"}) {
    const std::string from = "config: \"" + cfg + "\"";
    ASSERT_NE(manifest.find(from), std::string::npos) << from;
    manifest.replace(manifest.find(from), from.size(), "config: \"" + dir + cfg + "\"");
  }
  const std::string tracker_config = "config: \"" + dir + "surveillance.pbtxt\"";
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

TEST(Faults, AKilledLockstepServiceEndsTheMissionAtOnceWithAReadableRecording) {
  Scenario s(std::string(ARGUS_SOURCE_DIR) + "/deploy/uav_mission/launch.pbtxt");
  ASSERT_TRUE(s.wait_ready(60s)) << s.output();
  std::this_thread::sleep_for(3s);
  const auto nav = s.pid_of("nav");
  ASSERT_TRUE(nav);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(*nav, SIGKILL), 0);
  const auto code = s.wait_exit(60s);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 15s) << "the run did not end soon enough";
  EXPECT_EQ(code, 128 + SIGKILL) << s.output();  // the required process' own code
  EXPECT_NE(s.output().find("nav exited (killed by SIGKILL)"), std::string::npos) << s.output();
  s.expect_clean();
  const std::string rec = find_file(s.run_dir(), "uav_mission.mcap");
  ASSERT_FALSE(rec.empty()) << s.output();
  auto bag = bag_counts(rec);
  EXPECT_TRUE(bag.complete) << bag.json;  // the recorder was stopped, not killed
  EXPECT_GT(bag.topics["vehicle/state"].messages, 10) << bag.json;
}

}  // namespace
}  // namespace argus::test
