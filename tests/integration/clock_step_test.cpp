// Steps of the wall clock in real-time mode (issue 11), simulated the way a host sees them:
// libfaketime (Debian's libfaketime, LD_PRELOAD) moves CLOCK_REALTIME of every process of the
// real-time surveillance_vtest scenario back 30 s and then an hour ahead while it runs, as NTP
// stepping the time or `date -s` would; CLOCK_MONOTONIC is left alone, as the kernel does.
// Expected: nothing waits on the wall clock (no stall, the run ends at the end of the video),
// the steps are flagged (the camera and the recorder count and report them, the recording's
// metadata and `argus bag info` list them), the recording's log times do not step while the
// stamps of the images do, and the tracker counts the frames it could not predict across.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "common/record/mcap_reader.hpp"
#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;
constexpr int64_t kSec = 1'000'000'000;
// The sizes of the two steps the tests make (-30 s, then +3600 s) as the services print them.
// A step is measured as wall minus monotonic time between two looks: a few ms off when the
// process is slow (3599.993 under TSan).
const std::string kBack30 = R"(back (29\.9|30\.0)\d* s)";
const std::string kAhead3600 = R"(ahead 3(599\.9|600\.0)\d* s)";

// The wall clock of every process reads the real one plus the offset in this file (libfaketime
// re-reads it at most once a second).
class SteppedWallClock {
 public:
  SteppedWallClock() : file_(write_temp_file("faketime_offset", "+0\n")) {}
  // Replaced in one step (write aside, rename): rewritten in place, a process could read the
  // file between truncation and write, take the empty offset for 0 and see two extra steps.
  void set_offset(const std::string& offset) {
    const std::string next = file_ + ".next";
    std::ofstream(next) << offset << "\n";
    std::filesystem::rename(next, file_);
  }
  [[nodiscard]] std::map<std::string, std::string> env() const {
    std::string asan = std::getenv("ASAN_OPTIONS") != nullptr ? std::getenv("ASAN_OPTIONS") : "";
    // A preloaded library comes before the sanitizer runtime in a sanitizer build: allowed.
    asan += std::string(asan.empty() ? "" : ":") + "verify_asan_link_order=0";
    return {{"LD_PRELOAD", ARGUS_LIBFAKETIME},
            {"FAKETIME_TIMESTAMP_FILE", file_},
            {"FAKETIME_CACHE_DURATION", "1"},
            {"FAKETIME_DONT_FAKE_MONOTONIC", "1"},
            {"ASAN_OPTIONS", asan}};
  }

 private:
  std::string file_;
};

// Every test here needs libfaketime.
class ClockSteps : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::string(ARGUS_LIBFAKETIME).find("NOTFOUND") == std::string::npos)
        << "libfaketime is missing: deploy/setup.sh installs it (Debian package libfaketime)";
  }
};

TEST_F(ClockSteps, TheRealTimeScenarioRidesOutWallClockStepsAndFlagsThem) {
  SteppedWallClock clock;
  // The deployment README recommends for hosts whose clock may step: no Fast DDS shared-memory
  // transport (its interprocess locks time out on the wall clock; a step ahead while one waits
  // aborts the process, a step back stalls delivery: 3 of about 14 runs of this test failed with
  // the default participant, 0 of 12 with this one). Data-sharing stays on.
  auto env = clock.env();
  env["ARGUS_DDS_PARTICIPANT"] = "argus_participant_udp";
  constexpr int kFrames = 200;  // 20 s at the scenario's 10 Hz
  Scenario s(write_temp_file("launch.pbtxt", deployed_manifest("surveillance_vtest")),
             {"--arg", "camera_vtest=--frames=" + std::to_string(kFrames)}, env);
  ASSERT_TRUE(s.wait_ready(60s)) << s.output();
  std::this_thread::sleep_for(5s);
  clock.set_offset("-30");  // back 30 s
  std::this_thread::sleep_for(5s);
  clock.set_offset("+3570");  // an hour ahead of that
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(s.wait_exit(90s), 0) << s.output();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 30s) << "the run stalled after the steps";
  s.expect_clean();
  const std::string out = s.output();

  // Flagged by the clock source and by the recorder, with the size of each step.
  for (const std::string who : {"camera_vtest", "recorder"}) {
    EXPECT_TRUE(std::regex_search(out, std::regex(who + ".*the wall clock stepped " + kBack30 + R"( \(step 1\))")))
        << who << "\n" << out;
    EXPECT_TRUE(std::regex_search(out, std::regex(who + ".*the wall clock stepped " + kAhead3600 + R"( \(step 2\))")))
        << who << "\n" << out;
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(argus-camera: published (\d+) frames.*, (\d+) steps of the wall clock)")))
      << out;
  EXPECT_EQ(std::stoi(m[1]), kFrames);
  EXPECT_EQ(std::stoi(m[2]), 2);
  EXPECT_NE(out.find("the wall clock stepped 2 times while recording"), std::string::npos) << out;
  // The tracker: one frame whose stamp went back, one after a gap; neither predicted across.
  EXPECT_NE(out.find("1 frames had a stamp not after the previous"), std::string::npos) << out;
  // (the hold after the first frame, about 3 s, may count as a gap too)
  EXPECT_TRUE(std::regex_search(out, std::regex(R"([12] frames came more than tracker.max_stamp_gap_s after the previous)")))
      << out;

  // The recording: complete, nothing lost, the steps in its metadata.
  const std::string rec = find_file(s.run_dir(), "surveillance_vtest.mcap");
  ASSERT_FALSE(rec.empty()) << out;
  const auto bag = bag_counts(rec);
  EXPECT_TRUE(bag.complete) << bag.json;
  EXPECT_EQ(bag.topics.at("camera/image").messages, kFrames) << bag.json;
  EXPECT_EQ(bag.topics.at("camera/image").lost, 0) << bag.json;
  EXPECT_EQ(bag.topics.at("surveillance/tracks").lost, 0) << bag.json;
  Process info_cmd(binary_path("argus"), {"bag", "info", rec});
  ASSERT_EQ(info_cmd.wait(30s), 0) << info_cmd.err();
  const std::string info = info_cmd.out();
  EXPECT_TRUE(std::regex_search(info, std::regex("clock: +the wall clock stepped " + kBack30 + R"( at [\d.]+ s, )" + kAhead3600 + R"( at [\d.]+ s)")))
      << info;

  // Log times never step (the duration is the run's), the images' stamps do, once each way.
  std::vector<std::pair<uint64_t, uint64_t>> images;  // (log time, publish time = stamp)
  std::map<uint16_t, std::string> topics;
  record::ScanVisitor v;
  v.on_channel = [&](const record::ChannelRecord& c) { topics[c.id] = c.topic; };
  v.on_message = [&](const record::MessageView& msg) {
    if (topics[msg.channel_id] == "camera/image") images.emplace_back(msg.log_time_ns, msg.publish_time_ns);
  };
  (void)record::scan_mcap(rec, v);
  ASSERT_EQ(images.size(), static_cast<size_t>(kFrames));
  int back = 0, ahead = 0;
  int64_t longest_log_gap = 0;
  for (size_t i = 1; i < images.size(); ++i) {
    const auto log_dt = static_cast<int64_t>(images[i].first - images[i - 1].first);
    EXPECT_GE(log_dt, 0) << "log time went back at image " << i;
    longest_log_gap = std::max(longest_log_gap, log_dt);
    const auto stamp_dt = static_cast<int64_t>(images[i].second - images[i - 1].second);
    if (stamp_dt < -29 * kSec && stamp_dt > -31 * kSec) {
      ++back;
    } else if (stamp_dt > 3599 * kSec && stamp_dt < 3601 * kSec) {
      ++ahead;
    } else {
      // Frames 0.1 s apart; the camera holds after the first frame until it is acknowledged.
      EXPECT_GT(stamp_dt, 0) << "image " << i;
      EXPECT_LT(stamp_dt, 6 * kSec) << "image " << i;
    }
  }
  EXPECT_EQ(back, 1);
  EXPECT_EQ(ahead, 1);
  const double log_s = static_cast<double>(images.back().first - images.front().first) * 1e-9;
  EXPECT_LT(log_s, 60.0) << "the recording's time axis followed a step";
  std::printf("wall clock stepped -30 s and +3600 s: %d images stored, 0 lost, %.1f s of log time, "
              "longest gap between two images taken by the recorder %.2f s\n",
              kFrames, log_s, static_cast<double>(longest_log_gap) * 1e-9);
}

// argus-dynamics in real time (its own process, no peers): it paces on the monotonic clock, so
// the steps neither stop nor hurry the simulation; it flags each, and its states' stamps jump.
TEST_F(ClockSteps, RealTimeDynamicsKeepsItsPaceAndFlagsTheSteps) {
  SteppedWallClock clock;
  DomainLease domain;
  Process dyn(binary_path("argus-dynamics"),
              {"--config", std::string(ARGUS_SOURCE_DIR) + "/deploy/uav_mission/dynamics.pbtxt", "--domain",
               domain.str(), "--set", "dds.time_mode=REALTIME", "--set", "lockstep_services=[]", "--set",
               "wait_for_subscribers=0", "--set", "duration_s=12"},
              clock.env());
  ASSERT_TRUE(eventually([&] { return dyn.err().find("take-off") != std::string::npos; }, 30s)) << dyn.err();
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(4s);
  clock.set_offset("-30");
  std::this_thread::sleep_for(4s);
  clock.set_offset("+3570");
  ASSERT_EQ(dyn.wait(60s), 0) << dyn.err();
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string err = dyn.err(), out = dyn.out();
  EXPECT_TRUE(std::regex_search(err, std::regex("the wall clock stepped " + kBack30))) << err;
  EXPECT_TRUE(std::regex_search(err, std::regex("the wall clock stepped " + kAhead3600))) << err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(([0-9.]+) s simulated in ([0-9.]+) s .*, (\d+) steps of the wall clock)")))
      << out;
  EXPECT_EQ(std::stoi(m[3]), 2) << out;
  EXPECT_NEAR(std::stod(m[2]), 12.0, 1.5) << "paced by the monotonic clock: 12 s simulated in about 12 s\n" << out;
  EXPECT_LT(took_s, 14.0) << out;
}

}  // namespace
}  // namespace argus::test
