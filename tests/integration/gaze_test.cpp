// The surveillance scenario of issue 9 end to end over real DDS between real processes, as
// README runs it: argus launch deploy/surveillance/launch.pbtxt (the plaza camera and the eyes
// rendered from the head plant's states, argus-surveillance, argus-gaze, argus-dynamics as the
// lockstep clock, argus-record), then `argus report gaze` with the world's truth.
//   - after the intrusion the walker is fixated within 0.5 s of simulated time; during pursuit
//     the fixation error stays under 5 px with every match on the walker; the depth error is
//     under 3 % at 3-8 m; the same scenario twice gives byte-identical head commands;
//   - a walker who leaves the field of view brings the head back to Waiting;
//   - a change of scene brightness is followed by the aperture control, tracking goes on.
//   - a pillar that hides the walker for a moment: the pursuit goes on afterwards;
// Also the scenario's configs agree with each other (ground pairs = the wide camera's model).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "argus/msg/gazePubSubTypes.h"
#include "camera_source.pb.h"
#include "common/config/loader.hpp"
#include "common/core/geometry.hpp"
#include "common/dds/cdr_decode.hpp"
#include "common/dds/topics.hpp"
#include "common/world/renderer.hpp"
#include "surveillance_tracker.pb.h"
#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

const std::string kDir = std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance";

struct GazeRun {
  std::string recording, report, picture, output;
  int exit = -1;
};

GazeRun run_scenario(const std::vector<std::string>& args, const std::string& world = kDir + "/world.pbtxt") {
  GazeRun r;
  Scenario s(kDir + "/launch.pbtxt", args);
  r.exit = s.wait_exit(300s).value_or(-1);
  r.output = s.output();
  s.expect_clean();
  r.recording = find_file(s.run_dir(), "surveillance.mcap");
  if (r.recording.empty()) return r;
  r.picture = temp_dir() + "/gaze.png";
  Process report(binary_path("argus"), {"report", "gaze", r.recording, "-o", r.picture, "--world", world});
  EXPECT_EQ(report.wait(60s), 0) << report.err();
  r.report = report.out();
  return r;
}

std::vector<msg::GazeStatus> statuses(const std::string& recording) {
  std::vector<msg::GazeStatus> out;
  for (const auto& bytes : recorded_payloads(recording, topics::kGazeStatus)) {
    msg::GazeStatus m;
    if (dds::decode_cdr<msg::GazeStatusPubSubType>(bytes, m)) out.push_back(m);
  }
  return out;
}

std::vector<std::string> world_args(const std::string& world) {
  return {"--arg", "camera_plaza=--set", "--arg", "camera_plaza=world_file=" + world,
          "--arg", "camera_head=--set",  "--arg", "camera_head=world_file=" + world};
}

TEST(SurveillanceScenario, TheHeadFixatesTheIntruderPursuesMeasuresDepthAndRepeatsItself) {
  const GazeRun a = run_scenario({});
  ASSERT_EQ(a.exit, 0) << a.output;
  ASSERT_FALSE(a.recording.empty()) << a.output;
  EXPECT_EQ(a.report.rfind("result: fixated\n", 0), 0u) << a.report;
  // Issue 9: fixated within 0.5 s of simulated time after the intrusion.
  const double delay = report_value(a.report, "fixation_delay_s");
  EXPECT_GE(delay, 0.0) << a.report;
  EXPECT_LE(delay, 0.5) << a.report;
  // Pursuit at walking speed (1.3 m/s): error under 5 px, every match on the walker.
  EXPECT_GT(report_value(a.report, "pursuit_frames"), 100) << a.report;
  EXPECT_GT(report_value(a.report, "truth_frames"), 100) << a.report;
  EXPECT_EQ(report_value(a.report, "off_target_frames"), 0) << a.report;
  EXPECT_LT(report_value(a.report, "max_on_target_error_px"), 5.0) << a.report;
  EXPECT_LT(report_value(a.report, "p95_on_target_error_px"), 5.0) << a.report;
  EXPECT_LE(report_value(a.report, "losses"), 1) << a.report;  // issue 30: at most one loss
  // Depth under 3 % at 3-8 m (the walker comes from 9 m to 4.4 m).
  EXPECT_GT(report_value(a.report, "depth_frames"), 50) << a.report;
  EXPECT_LT(report_value(a.report, "max_depth_error"), 3.0) << a.report;  // printed in %
  // Issue 30: the lens focused on the target (within its depth of field) in pursuit.
  EXPECT_GT(report_value(a.report, "focus_frames"), 50) << a.report;
  EXPECT_GE(report_value(a.report, "focus_in_depth_of_field"), 95.0) << a.report;  // printed in %
  EXPECT_NE(a.report.find("waiting -> saccade  (target cued"), std::string::npos) << a.report;
  EXPECT_TRUE(std::filesystem::exists(a.picture) && std::filesystem::file_size(a.picture) > 10000);
  // Determinism: the same scenario again, byte for byte.
  const GazeRun b = run_scenario({});
  ASSERT_FALSE(b.recording.empty()) << b.output;
  for (const char* topic : {topics::kHeadCommand, topics::kGazeStatus, topics::kHeadState, topics::kSurveillanceTracks}) {
    const auto pa = recorded_payloads(a.recording, topic), pb = recorded_payloads(b.recording, topic);
    EXPECT_GT(pa.size(), 200u) << topic;
    EXPECT_TRUE(pa == pb) << topic << " differs between two runs (" << pa.size() << " vs " << pb.size() << ")";
  }
}

// Issue 30: the eyes through the thin lens (stereo_head.defocus): the frames argus-camera sends
// over DDS are blurred where the lens is out of focus, the head still fixates and keeps the
// walker in its depth of field, and the run repeats itself byte for byte.
TEST(SurveillanceScenario, WithALensThatFocusesTheRunKeepsTheWalkerInFocusAndRepeatsItself) {
  const std::vector<std::string> lens{"--arg", "camera_head=--set", "--arg", "camera_head=stereo_head.defocus=true"};
  const GazeRun a = run_scenario(lens);
  ASSERT_EQ(a.exit, 0) << a.output;
  ASSERT_FALSE(a.recording.empty()) << a.output;
  EXPECT_EQ(a.report.rfind("result: fixated\n", 0), 0u) << a.report;
  EXPECT_GT(report_value(a.report, "focus_frames"), 50) << a.report;
  EXPECT_GE(report_value(a.report, "focus_in_depth_of_field"), 95.0) << a.report;
  // The lens changed the eyes' images: not the pinhole run's frames.
  const GazeRun pinhole_images = run_scenario({});
  ASSERT_FALSE(pinhole_images.recording.empty()) << pinhole_images.output;
  EXPECT_FALSE(recorded_payloads(a.recording, topics::kGazeFovea) ==
               recorded_payloads(pinhole_images.recording, topics::kGazeFovea));
  const GazeRun b = run_scenario(lens);
  ASSERT_FALSE(b.recording.empty()) << b.output;
  for (const char* topic : {topics::kHeadCommand, topics::kGazeStatus, topics::kGazeFovea}) {
    const auto pa = recorded_payloads(a.recording, topic), pb = recorded_payloads(b.recording, topic);
    EXPECT_GT(pa.size(), 100u) << topic;
    EXPECT_TRUE(pa == pb) << topic << " differs between two runs (" << pa.size() << " vs " << pb.size() << ")";
  }
}

// The walker starts inside the area, passes beside the head and walks behind it, beyond the
// pan range: the head loses them and waits.
TEST(SurveillanceScenario, AWalkerWhoLeavesTheFieldOfViewBringsTheHeadBackToWaiting) {
  const std::string world = write_temp_file("leaving_world.pbtxt", R"(
scene: PLAZA
seed: 1
target_id: 100
plaza {
  random_people: 0
  person {
    id: 100
    speed_mps: 1.3
    loop: false
    waypoint { x_m: 2.000 y_m: -7.000 } waypoint { x_m: 4.000 y_m: -7.000 }
    waypoint { x_m: 4.223 y_m: -7.025 } waypoint { x_m: 4.434 y_m: -7.099 }
    waypoint { x_m: 4.623 y_m: -7.218 } waypoint { x_m: 4.782 y_m: -7.377 }
    waypoint { x_m: 4.901 y_m: -7.566 } waypoint { x_m: 4.975 y_m: -7.777 }
    waypoint { x_m: 5.000 y_m: -8.000 } waypoint { x_m: 5.000 y_m: -14.500 }
  }
}
)");
  const GazeRun r = run_scenario(world_args(world), world);
  ASSERT_EQ(r.exit, 0) << r.output;
  EXPECT_EQ(r.report.rfind("result: fixated\n", 0), 0u) << r.report;
  EXPECT_EQ(r.report.find("final_state: waiting\n") != std::string::npos, true) << r.report;
  // It was pursued, then lost: the last transition is the loss, after the pursuit.
  const auto all = statuses(r.recording);
  ASSERT_GT(all.size(), 200u);
  double pursued_until = -1, lost_at = -1;
  for (const auto& s : all) {
    const double t = static_cast<double>(s.header().stamp_ns()) * 1e-9;
    if (s.state() == msg::GAZE_PURSUIT || s.state() == msg::GAZE_VERGENCE) pursued_until = t;
    if (s.transitioned() && s.state() == msg::GAZE_WAITING) lost_at = t;
  }
  EXPECT_GT(pursued_until, 4.0) << r.report;
  EXPECT_GT(lost_at, pursued_until) << r.report;
  EXPECT_EQ(all.back().state(), msg::GAZE_WAITING);
  EXPECT_NE(r.report.find("-> waiting  (target lost"), std::string::npos) << r.report;
}

// A 0.12 m pillar 3.7 m in front of the head crosses the line of sight to the walker at about
// 5.7 s (as in the closed-loop test, offline/test): the correlation loses them for a moment,
// the filters carry the pursuit through, and the walker is pursued again afterwards.
TEST(SurveillanceScenario, AWalkerHiddenForAMomentByAPillarIsStillPursuedAfterwards) {
  std::ifstream in(kDir + "/world.pbtxt");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Into the plaza block, which the file closes last.
  ASSERT_NE(text.rfind('}'), std::string::npos);
  text = text.substr(0, text.rfind('}')) + "  pillar { x_m: -0.3 y_m: -8.3 }\n}\n";
  const std::string world = write_temp_file("pillar_world.pbtxt", text);
  const GazeRun r = run_scenario(world_args(world), world);
  ASSERT_EQ(r.exit, 0) << r.output;
  EXPECT_EQ(r.report.rfind("result: fixated\n", 0), 0u) << r.report;
  EXPECT_EQ(report_value(r.report, "off_target_frames"), 0) << r.report;
  int hidden = 0, seen_after = 0;
  double first_hidden = -1;
  bool lost = false;
  for (const auto& s : statuses(r.recording)) {
    const double t = static_cast<double>(s.header().stamp_ns()) * 1e-9;
    const bool pursuing = s.state() == msg::GAZE_PURSUIT || s.state() == msg::GAZE_VERGENCE;
    if (pursuing && !s.target_visible()) {
      ++hidden;
      if (first_hidden < 0) first_hidden = t;
    }
    if (first_hidden >= 0 && pursuing && s.target_visible() && t > first_hidden + 0.5) ++seen_after;
    if (t > 2.5 && s.transitioned() && s.state() == msg::GAZE_WAITING) lost = true;
  }
  EXPECT_GT(hidden, 3) << "the pillar never hid the walker\n" << r.report;
  EXPECT_GT(seen_after, 40) << r.report;
  EXPECT_FALSE(lost) << r.report;
}

// At 5 s the plaza darkens to 35 % of its light: the aperture opens (a smaller f-number) while
// the walker is pursued, and the pursuit goes on.
TEST(SurveillanceScenario, TheApertureFollowsAChangeOfSceneBrightness) {
  const GazeRun r = run_scenario({"--arg", "camera_head=--set", "--arg", "camera_head=stereo_head.brightness_change_s=5", "--arg",
                     "camera_head=--set", "--arg", "camera_head=stereo_head.brightness_after=0.35"});
  ASSERT_EQ(r.exit, 0) << r.output;
  EXPECT_EQ(r.report.rfind("result: fixated\n", 0), 0u) << r.report;
  EXPECT_EQ(report_value(r.report, "off_target_frames"), 0) << r.report;
  double before = 0, after = 0;
  int nb = 0, na = 0;
  bool lost_after_change = false;
  for (const auto& s : statuses(r.recording)) {
    const double t = static_cast<double>(s.header().stamp_ns()) * 1e-9;
    if (t >= 4.0 && t < 5.0) before += s.aperture_f_number(), ++nb;
    if (t >= 8.0) after += s.aperture_f_number(), ++na;
    if (t > 5.0 && s.transitioned() && s.state() == msg::GAZE_WAITING) lost_after_change = true;
  }
  ASSERT_GT(nb, 10);
  ASSERT_GT(na, 10);
  before /= nb;
  after /= na;
  EXPECT_LT(after, before - 0.5) << "aperture f/" << before << " before, f/" << after << " after the change";
  EXPECT_FALSE(lost_after_change) << r.report;
}

// The surveillance tracker's ground pairs are ground points and their pixels in the wide
// camera (camera_plaza.pbtxt): recomputed here from the camera model, to 0.01 px.
TEST(SurveillanceScenarioConfig, TheGroundPairsAreTheWideCamerasProjection) {
  config::CameraSourceConfig cam;
  config::SurveillanceTrackerConfig tracker;
  config::LoadedConfig l1, l2;
  config::load(kDir + "/camera_plaza.pbtxt", {}, &cam, &l1);
  config::load(kDir + "/surveillance.pbtxt", {}, &tracker, &l2);
  const auto& c = cam.world_camera();
  const Eigen::Isometry3d T = world::camera_pose({c.x_m(), c.y_m(), c.z_m()}, geometry::deg_to_rad(c.yaw_deg()),
                                                 geometry::deg_to_rad(c.pitch_down_deg()),
                                                 geometry::deg_to_rad(c.roll_deg()));
  const world::PinholeCamera k = world::pinhole_from_hfov(static_cast<int>(c.width_px()), static_cast<int>(c.height_px()),
                                                          geometry::deg_to_rad(cam.intrinsics().hfov_deg()));
  ASSERT_GE(tracker.ground_points_size(), 4);
  for (const auto& g : tracker.ground_points()) {
    const Eigen::Vector3d p = T.inverse() * Eigen::Vector3d(g.ground_x_m(), g.ground_y_m(), 0.0);
    ASSERT_GT(p.z(), 0.0);
    EXPECT_NEAR(k.fx_px * p.x() / p.z() + k.cx_px, g.image_x_px(), 0.01) << g.ground_x_m() << ", " << g.ground_y_m();
    EXPECT_NEAR(k.fy_px * p.y() / p.z() + k.cy_px, g.image_y_px(), 0.01) << g.ground_x_m() << ", " << g.ground_y_m();
  }
}

}  // namespace
}  // namespace argus::test
