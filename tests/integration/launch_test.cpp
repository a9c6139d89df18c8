// argus launch, process by process: start/stop, readiness, restarts, ends of runs, manifest
// errors, and what a killed launcher leaves behind.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <thread>

#include "argus/msg/sensorPubSubTypes.h"
#include "common/dds/qos_profiles.hpp"
#include "common/launch/shm_files.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

// A camera (synthetic, endless, 30 Hz) and a probe after it; `camera_extra` goes into the
// camera's process block.
std::string camera_and_probe(const std::string& topic, const std::string& camera_extra = "",
                             const std::string& probe_extra = "") {
  return "name: \"cam_probe\"\n"
         "grace_period_s: 3\n"
         "process {\n"
         "  name: \"camera\"\n"
         "  binary: \"argus-camera\"\n"
         "  args: [\"--topic\", \"" + topic + "\", \"--rate\", \"30\"]\n"
         "  ready { status: true timeout_s: 20 }\n" +
         camera_extra +
         "}\n"
         "process {\n"
         "  name: \"probe\"\n"
         "  binary: \"argus-image-probe\"\n"
         "  args: [\"--topic\", \"" + topic + "\", \"--print-every\", \"30\"]\n"
         "  after: \"camera\"\n"
         "  ready { first_sample_topic: \"" + topic + "\" timeout_s: 20 }\n" +
         probe_extra +
         "}\n";
}

TEST(Launch, StartsTwoProcessesAndStopsThemInReverseOrder) {
  const std::string topic = unique_name("launch") + "/image";
  Scenario s(write_temp_file("launch.pbtxt", camera_and_probe(topic)));
  ASSERT_TRUE(s.wait_ready(30s)) << s.output();
  const auto images = s.collect<msg::ImagePubSubType>(topic, qos::kImageStream, 5, 10s);
  ASSERT_EQ(images.size(), 5u) << s.output();
  EXPECT_EQ(images[0].width_px(), 640u);

  EXPECT_EQ(s.stop(SIGTERM), 0) << s.output();
  const std::string out = s.output();
  const auto probe_stop = out.find("stopped probe");
  const auto camera_stop = out.find("stopped camera");
  ASSERT_NE(probe_stop, std::string::npos) << out;
  ASSERT_NE(camera_stop, std::string::npos) << out;
  EXPECT_LT(probe_stop, camera_stop) << "stop order is not the reverse of the start order";
  // Children's output is prefixed with their names and kept in per-process logs.
  EXPECT_NE(out.find("camera | "), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(s.run_dir()) / "camera.log"));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(s.run_dir()) / "probe.log"));
  s.expect_clean();
}

TEST(Launch, SigintStopsEverythingCleanly) {
  const std::string topic = unique_name("launch") + "/image";
  Scenario s(write_temp_file("launch.pbtxt", camera_and_probe(topic)));
  ASSERT_TRUE(s.wait_ready(30s)) << s.output();
  EXPECT_EQ(s.stop(SIGINT), 0) << s.output();
  EXPECT_NE(s.output().find("run ended: stop signal; exit code 0"), std::string::npos) << s.output();
  s.expect_clean();
}

TEST(Launch, ReadinessTimeoutIsReportedClearly) {
  // 1 s (longer under a sanitizer). On a loaded machine the probe may not even have made its
  // participant by then, so the launcher may rightly have seen no /dev/shm file of it.
  const std::string timeout = std::to_string(kSanitizerSlowdown);
  const std::string manifest =
      "process {\n"
      "  name: \"probe\"\n"
      "  binary: \"argus-image-probe\"\n"
      "  args: [\"--topic\", \"nobody/publishes/this\"]\n"
      "  ready { first_sample_topic: \"nobody/publishes/this\" timeout_s: " + timeout + " }\n"
      "}\n";
  Scenario s(write_temp_file("launch.pbtxt", manifest));
  const auto code = s.wait_exit(30s);
  ASSERT_TRUE(code.has_value()) << s.output();
  EXPECT_EQ(*code, 1);
  EXPECT_NE(s.output().find("probe: not ready after " + timeout + ".0 s (waiting for a first sample on "
                            "'nobody/publishes/this')"),
            std::string::npos)
      << s.output();
  s.expect_clean(/*dds_ran=*/false);
}

TEST(Launch, CrashedChildIsNoticedRestartedAndTheOthersKeepRunning) {
  const std::string topic = unique_name("launch") + "/image";
  // Both have a restart policy: a process killed inside one of Fast DDS' shared-memory locks
  // (its port and data-sharing mutexes are not robust) can take a peer down with
  // "Interprocess mutex timeout" a second later. The launcher restarts that peer too.
  const std::string restart = "  restart { policy: ON_FAILURE max_restarts: 2 backoff_s: 0.2 }\n";
  Scenario s(write_temp_file("launch.pbtxt", camera_and_probe(topic, restart, restart)));
  ASSERT_TRUE(s.wait_ready(30s)) << s.output();
  const auto camera = s.pid_of("camera");
  const auto probe = s.pid_of("probe");
  ASSERT_TRUE(camera && probe);
  // The camera's shared memory as it streams (the probe is ready: the first image went out);
  // then the launcher, which looks every 250 ms, must have seen it before the camera dies:
  // three of its scans. (Not through a participant of the test: it would share the segments
  // of the process about to be killed.)
  const auto shm_before = launch::mapped_shm_files(*camera);
  ASSERT_FALSE(shm_before.empty());
  std::this_thread::sleep_for(750ms);

  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(*camera, SIGKILL), 0);
  ASSERT_TRUE(s.wait_for_output("camera exited (killed by SIGKILL); restart 1/2", 5s)) << s.output();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1500ms) << "the crash was noticed too late";
  // Restarted with a new pid and ready again.
  ASSERT_TRUE(s.wait_for_output("camera ready", 30s, 2)) << s.output();
  EXPECT_NE(*s.pid_of("camera"), *camera);
  // The probe kept running, or (see above) was restarted: either way one is running now.
  const bool probe_restarted = s.output().find("probe exited") != std::string::npos;
  if (!probe_restarted) {
    EXPECT_EQ(*s.pid_of("probe"), *probe);
  } else {
    ASSERT_TRUE(s.wait_for_output("probe ready", 30s, 2)) << s.output();
  }
  EXPECT_EQ(::kill(*s.pid_of("probe"), 0), 0) << s.output();
  // The dead camera's segments were removed (none of them is mapped by anyone now).
  const auto in_use = launch::shm_files_in_use();
  for (const auto& f : shm_before) {
    if (in_use.count(f) == 0) {
      EXPECT_FALSE(std::filesystem::exists(f)) << f << " of the killed camera was left";
    }
  }
  const auto images = s.collect<msg::ImagePubSubType>(topic, qos::kImageStream, 3, 10s);
  EXPECT_EQ(images.size(), 3u) << "the restarted camera does not publish";
  EXPECT_EQ(s.stop(), 0) << s.output();
  EXPECT_NE(s.output().find("camera: exit code 0, restarted 1 times"), std::string::npos)
      << s.output();
  s.expect_clean();
}

TEST(Launch, RequiredProcessExitingEndsTheRunWithItsCode) {
  const std::string topic = unique_name("launch") + "/image";
  // The camera's source does not exist: it exits 2 at start-up.
  Scenario s(write_temp_file(
      "launch.pbtxt",
      "process {\n"
      "  name: \"camera\"\n"
      "  binary: \"argus-camera\"\n"
      "  args: [\"--source\", \"video:/nonexistent/clip.avi\"]\n"
      "}\n"));
  const auto code = s.wait_exit(30s);
  ASSERT_TRUE(code.has_value()) << s.output();
  EXPECT_EQ(*code, 2) << s.output();
  EXPECT_NE(s.output().find("required process camera exited (exit code 2)"), std::string::npos)
      << s.output();
  EXPECT_NE(s.output().find("clip.avi' does not exist"), std::string::npos) << s.output();
  s.expect_clean(/*dds_ran=*/false);
}

TEST(Launch, TheProcessThatEndsTheRunDecidesTheExitCode) {
  const std::string topic = unique_name("launch") + "/image";
  Scenario s(write_temp_file(
      "launch.pbtxt",
      camera_and_probe(topic, "", "  ends_run: true\n  args: [\"--count\", \"10\"]\n")));
  const auto code = s.wait_exit(60s);
  ASSERT_TRUE(code.has_value()) << s.output();
  EXPECT_EQ(*code, 0) << s.output();
  EXPECT_NE(s.output().find("run ended: probe exited (exit code 0)"), std::string::npos)
      << s.output();
  EXPECT_NE(s.output().find("received 10 images"), std::string::npos) << s.output();
  s.expect_clean();
}

TEST(Launch, KilledLauncherTakesItsChildrenWithIt) {
  const std::string topic = unique_name("launch") + "/image";
  Scenario s(write_temp_file("launch.pbtxt", camera_and_probe(topic)));
  ASSERT_TRUE(s.wait_ready(30s)) << s.output();
  std::this_thread::sleep_for(500ms);
  std::set<std::string> shm;
  for (const pid_t pid : s.all_pids()) {
    const auto f = launch::mapped_shm_files(pid);
    shm.insert(f.begin(), f.end());
  }
  s.stop(SIGKILL);
  // Children die with it (PR_SET_PDEATHSIG): no orphans.
  for (const pid_t pid : s.all_pids()) {
    EXPECT_TRUE(eventually([&] { return ::kill(pid, 0) != 0 || !std::filesystem::exists(
                                     "/proc/" + std::to_string(pid) + "/status"); },
                           5s))
        << "orphan " << pid;
  }
  // Nobody was left to clean up after them: the test does, and checks that it could.
  (void)launch::remove_unused_shm_files(shm);
  const auto in_use = launch::shm_files_in_use();
  for (const auto& f : shm) {
    if (in_use.count(f) == 0) {
      EXPECT_FALSE(std::filesystem::exists(f)) << f;
    }
  }
}

}  // namespace
}  // namespace argus::test
