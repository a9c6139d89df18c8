// The uav_mission scenario end to end over real DDS, as README's main job runs it: argus launch
// deploy/uav_mission/launch.pbtxt (argus-dynamics, argus-camera, argus-nav, argus-record in
// lockstep), then `argus report mission` on the recording.
//   - every goal of deploy/uav_mission/nav.pbtxt is reached and landed on within 1 m, without
//     a collision (the navigator steers on images alone: flow_junction, seed 002);
//   - the same mission twice gives byte-identical recordings;
//   - the report's summary and picture.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "common/dds/topics.hpp"
#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

const std::string kManifest = std::string(ARGUS_SOURCE_DIR) + "/deploy/uav_mission/launch.pbtxt";

struct Flight {
  std::string recording;   ///< the run's uav_mission.mcap
  std::string report;      ///< `argus report mission` stdout
  std::string picture;
  std::string output;      ///< the launcher's
  int launch_exit = -1;
};

Flight fly(const std::vector<std::string>& extra_args) {
  Flight f;
  Scenario s(kManifest, extra_args);
  f.launch_exit = s.wait_exit(300s).value_or(-1);
  f.output = s.output();
  s.expect_clean();
  f.recording = find_file(s.run_dir(), "uav_mission.mcap");
  if (f.recording.empty()) return f;
  f.picture = temp_dir() + "/mission.png";
  Process report(binary_path("argus"), {"report", "mission", f.recording, "-o", f.picture});
  EXPECT_EQ(report.wait(60s), 0) << report.err();
  f.report = report.out();
  return f;
}

void expect_reached(const Flight& f) {
  ASSERT_EQ(f.launch_exit, 0) << f.output;
  ASSERT_FALSE(f.recording.empty()) << "no uav_mission.mcap in the run folder\n" << f.output;
  EXPECT_EQ(f.report.rfind("result: reached\n", 0), 0u) << f.report << f.output;
  const double landing = report_value(f.report, "landing_error_m");
  EXPECT_GE(landing, 0.0) << f.report;
  EXPECT_LT(landing, 1.0) << f.report;
  EXPECT_GT(report_value(f.report, "path_length_m"), 20.0) << f.report;
  EXPECT_EQ(f.output.find("collision"), std::string::npos) << f.output;
  EXPECT_TRUE(std::filesystem::exists(f.picture) && std::filesystem::file_size(f.picture) > 10000) << f.picture;
}

// The default goal (nav.pbtxt goal_name), exactly as `deploy/run.sh demo` flies it, twice.
TEST(UavMission, TheDefaultMissionTurnsIntoTheNarrowStreetLandsAtTheGoalAndIsRepeatable) {
  const Flight a = fly({});
  expect_reached(a);
  // One junction: left from the 20 m street into the 8 m one (the report lists it).
  EXPECT_NE(a.report.find("junction_decisions: 1\n"), std::string::npos) << a.report;
  EXPECT_NE(a.report.find("): left"), std::string::npos) << a.report;
  const Flight b = fly({});
  ASSERT_FALSE(b.recording.empty()) << b.output;
  for (const char* topic : {topics::kVehicleState, topics::kNavCommand, topics::kNavDiagnostics, topics::kMissionEvent}) {
    const auto pa = recorded_payloads(a.recording, topic);
    const auto pb = recorded_payloads(b.recording, topic);
    // Mission events are few (take-off, goal reached, landed); the streams are long.
    EXPECT_GT(pa.size(), topic == std::string(topics::kMissionEvent) ? 1u : 100u) << topic;
    EXPECT_TRUE(pa == pb) << topic << " differs between two runs of the same mission (" << pa.size() << " vs "
                          << pb.size() << " messages)";
  }
  // The same report, but for the picture's path (each flight writes its own).
  const auto without_picture = [](const std::string& r) { return r.substr(0, r.find("picture: ")); };
  EXPECT_EQ(without_picture(a.report), without_picture(b.report));
}

class UavMissionGoal : public ::testing::TestWithParam<const char*> {};

TEST_P(UavMissionGoal, IsReachedAndLandedOn) {
  const Flight f = fly({"--arg", std::string("nav=--goal-name=") + GetParam()});
  expect_reached(f);
  EXPECT_NE(f.output.find(std::string("'") + GetParam() + "'"), std::string::npos) << "the goal was not picked";
}

// The other goals of deploy/uav_mission/nav.pbtxt.
INSTANTIATE_TEST_SUITE_P(Goals, UavMissionGoal,
                         ::testing::Values("wide_to_narrow_right", "wide_to_wide_left", "wide_straight",
                                           "far_narrow_right"));

// The same scenario in real time (every service REALTIME, the dynamics paced by the wall
// clock, no lockstep): for 25 s states, frames and commands flow (one per state, but for a
// few a loaded machine may drop), it takes off and takes the same decision at the narrow
// street as in lockstep.
TEST(UavMission, InRealTimeItFliesPacedByTheClockAndDecidesAsInLockstep) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // Measured under ASan (Debug): the camera renders 8.7 instead of 30 Hz and the navigator
  // falls behind the vehicle; the closed loop itself is what this test checks, so it needs an
  // uninstrumented build. Every lockstep mission test runs under the sanitizers.
  GTEST_SKIP() << "real-time closed loop: needs the speed of an uninstrumented build";
#endif
  Scenario s(kManifest, {"--arg", "dynamics=--set", "--arg", "dynamics=dds.time_mode=REALTIME", "--arg",
                         "dynamics=--set", "--arg", "dynamics=lockstep_services=[]", "--arg", "camera_uav=--set",
                         "--arg", "camera_uav=dds.time_mode=REALTIME", "--arg", "nav=--set", "--arg",
                         "nav=dds.time_mode=REALTIME"});
  ASSERT_TRUE(s.wait_for_output("navigator in control", 60s)) << s.output();
  std::this_thread::sleep_for(25s);
  EXPECT_EQ(s.stop(), 0) << s.output();
  const std::string out = s.output();
  s.expect_clean();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(argus-dynamics: (\d+) states, ([0-9.]+) s simulated in ([0-9.]+) s \(([0-9.]+)x real time\), 0 head states, (\d+) commands applied)")))
      << out;
  const int states = std::stoi(m[1]);
  // Paced by the wall clock, not run free (lockstep runs at 3-5x): a loose functional bound,
  // not a performance figure (mission_bench measures speed).
  EXPECT_NEAR(std::stod(m[4]), 1.0, 0.5) << out;
  EXPECT_GT(states, 25 * 15) << out;                     // about 25 Hz for 25 s
  EXPECT_GE(std::stoi(m[5]), states * 9 / 10) << out;    // the navigator answered nearly every state
  const std::string recording = find_file(s.run_dir(), "uav_mission.mcap");
  ASSERT_FALSE(recording.empty()) << out;
  Process report(binary_path("argus"), {"report", "mission", recording});
  ASSERT_EQ(report.wait(60s), 0) << report.err();
  const std::string r = report.out();
  EXPECT_EQ(r.rfind("result: timeout\n", 0), 0u) << r;  // stopped mid-flight
  EXPECT_LT(report_value(r, "time_s"), 40.0) << r;            // times from the first state, not the epoch
  ASSERT_TRUE(std::regex_search(r, m, std::regex(R"(at \(([0-9.]+), ([0-9.]+)\): left)")))
      << "no left turn at the narrow street\n" << r;
  EXPECT_NEAR(std::stod(m[1]), 24.2, 3.0) << r;  // lockstep: x = 24.2
}

// The egomotion_sensors strategy (seed 000) over DDS: deploy/uav_course flies the obstacle
// course (pillars, the 3 m ceiling section, the frontal obstacle, the object crossing at
// 1.2 m/s) to its far end. The navigator takes the camera's mount from camera_info.
TEST(UavCourse, EgomotionSensorsFliesTheObstacleCourseToItsEnd) {
  Scenario s(std::string(ARGUS_SOURCE_DIR) + "/deploy/uav_course/launch.pbtxt");
  const auto code = s.wait_exit(300s);
  const std::string out = s.output();
  s.expect_clean();
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("camera mount from camera_info: 0.20 m forward, pitched 5.0 deg down"), std::string::npos) << out;
  EXPECT_EQ(out.find("collision"), std::string::npos) << out;
  const std::string recording = find_file(s.run_dir(), "uav_course.mcap");
  ASSERT_FALSE(recording.empty()) << out;
  const std::string picture = temp_dir() + "/course.png";
  Process report(binary_path("argus"), {"report", "mission", recording, "-o", picture, "--world",
                                        std::string(ARGUS_SOURCE_DIR) + "/deploy/uav_course/world.pbtxt"});
  ASSERT_EQ(report.wait(60s), 0) << report.err();
  const std::string r = report.out();
  EXPECT_EQ(r.rfind("result: reached\n", 0), 0u) << r;
  EXPECT_LT(report_value(r, "landing_error_m"), 1.0) << r;
  EXPECT_NE(r.find("strategy: egomotion_sensors"), std::string::npos) << r;
  EXPECT_TRUE(std::filesystem::exists(picture)) << picture;
}

TEST(UavMission, AnUnknownGoalNameIsAClearStartUpError) {
  Scenario s(kManifest, {"--arg", "nav=--goal-name=atlantis"});
  const auto code = s.wait_exit(60s);
  EXPECT_EQ(code, 2) << s.output();
  EXPECT_NE(s.output().find("'atlantis' is not among `goals`"), std::string::npos) << s.output();
  s.expect_clean(false);
}

}  // namespace
}  // namespace argus::test
