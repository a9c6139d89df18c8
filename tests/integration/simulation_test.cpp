// The simulated UAV over real DDS: argus-dynamics as the lockstep clock master, argus-camera
// rendering the city from each vehicle state, argus-record storing both.
//   - the same run twice gives byte-identical recordings (states and images);
//   - hovering: the vehicle climbs to and holds the take-off altitude (10 m);
//   - a stand-in navigator in this test (reads states, commands, reports steps) flies the
//     vehicle into a facade: the collision ends the mission with an event naming it;
//   - the binocular head: argus-dynamics simulates it alone, argus-camera renders both eyes
//     from every head state, and a stand-in gaze controller here turns it;
//   - the plaza camera publishes the people and the target with each frame's stamp.

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "argus/msg/headPubSubTypes.h"
#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/truthPubSubTypes.h"
#include "argus/msg/vehiclePubSubTypes.h"
#include "common/convert/geometry.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/step_reporter.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "tests/support/cdr.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

constexpr double kSeconds = 6.0;
constexpr int kStates = 151;  // 25 Hz for 6 s, plus the state at t = 0

struct SimRun {
  std::string file;
  std::string dynamics_out, camera_err;
  int dynamics_exit = -1;
};

SimRun run_lockstep_flight() {
  SimRun r;
  DomainLease d;
  r.file = temp_dir() + "/flight.mcap";
  Process rec(binary_path("argus-record"), {"--domain", d.str(), "-o", r.file, "--topics",
                                            topics::kCameraImage, topics::kVehicleState});
  EXPECT_TRUE(eventually([&] { return rec.err().find("recording to") != std::string::npos; }, 20s)) << rec.err();
  Process cam(binary_path("argus-camera"),
              {"--domain", d.str(), "--source", "synthetic:city_forward", "--set", "dds.time_mode=LOCKSTEP",
               "--set", "world_camera.width_px=160", "--set", "world_camera.height_px=120",
               "--wait-subscribers", "1", "--set", "qos_profile=lossless"});
  Process dyn(binary_path("argus-dynamics"), {"--domain", d.str(), "--duration", std::to_string(kSeconds),
                                              "--set", "dds.time_mode=LOCKSTEP", "--lockstep", "camera",
                                              "--wait-subscribers", "2"});  // the camera and the recorder
  const auto code = dyn.wait(120s);
  r.dynamics_exit = code.value_or(-1);
  r.dynamics_out = dyn.out() + dyn.err();
  std::this_thread::sleep_for(300ms);
  cam.signal(SIGINT);
  EXPECT_EQ(cam.wait(20s), 0) << cam.err();
  r.camera_err = cam.err();
  rec.signal(SIGINT);
  EXPECT_EQ(rec.wait(30s), 0) << rec.err();
  return r;
}

TEST(Simulation, LockstepFlightTwiceGivesIdenticalRecordingsAndHoversAtTenMetres) {
  const SimRun a = run_lockstep_flight();
  ASSERT_EQ(a.dynamics_exit, 0) << a.dynamics_out;
  const SimRun b = run_lockstep_flight();
  ASSERT_EQ(b.dynamics_exit, 0) << b.dynamics_out;
  const auto states = recorded_payloads(a.file, topics::kVehicleState);
  EXPECT_EQ(states.size(), static_cast<size_t>(kStates));
  EXPECT_EQ(recorded_payloads(a.file, topics::kCameraImage).size(), static_cast<size_t>(kStates));
  Process diff(binary_path("argus"), {"bag", "diff", a.file, b.file});
  EXPECT_EQ(diff.wait(60s), 0) << diff.out() << diff.err();

  // Every frame carries the stamp of the state it was rendered from, in the same order.
  const auto images = recorded_payloads(a.file, topics::kCameraImage);
  ASSERT_EQ(images.size(), states.size());
  for (size_t i = 0; i < states.size(); ++i) {
    const auto s = from_cdr<msg::VehicleStatePubSubType>(states[i]);
    const auto im = from_cdr<msg::ImagePubSubType>(images[i]);
    ASSERT_EQ(im.header().stamp_ns(), s.header().stamp_ns()) << i;
  }
  // Seed 002: climb to and hold ten metres. After 6 s the climb is over.
  const auto last = from_cdr<msg::VehicleStatePubSubType>(states.back());
  EXPECT_NEAR(last.T_world_body().position_m().z(), 10.0, 0.1);
  EXPECT_EQ(last.header().stamp_ns(), static_cast<int64_t>(kSeconds * 1e9));
  EXPECT_FALSE(last.collided());
}

TEST(Simulation, FlyingIntoAFacadeEndsTheMissionWithACollisionEvent) {
  // The vehicle starts at 10 m in street 0 (along +x, 8 m wide) and this test, as a lockstep
  // navigator, commands 4 m/s heading north (+y): into the buildings of the first block.
  DomainLease d;
  dds::ParticipantOptions po;
  po.domain_id = d.id();
  po.name = "navigator";
  dds::Participant p(po);
  dds::StatusPublisher status(p, "navigator", 0.2);
  dds::Reader<msg::VehicleStatePubSubType> states(p, topics::kVehicleState, qos::kLossless, dds::ReaderOptions{4096});
  dds::Reader<msg::MissionEventPubSubType> events(p, topics::kMissionEvent, qos::kLossless);
  dds::Writer<msg::NavCommandPubSubType> commands(p, topics::kNavCommand, qos::kLossless);
  dds::StepReporter steps(p, "navigator", true);
  status.set_state(msg::SERVICE_READY, "test navigator");
  Process dyn(binary_path("argus-dynamics"),
              {"--domain", d.str(), "--duration", "30", "--set", "dds.time_mode=LOCKSTEP", "--lockstep",
               "navigator", "--set", "initial.x_m=20", "--set", "initial.z_m=10"});
  msg::VehicleState s;
  msg::NavCommand cmd;
  cmd.mode(msg::NAV_FLY);
  cmd.yaw_ref_rad(M_PI / 2);
  cmd.forward_speed_mps(4.0);
  cmd.hold_altitude(true);
  cmd.altitude_m(10.0);
  int n = 0;
  bool collided = false;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!collided && std::chrono::steady_clock::now() < deadline) {
    if (!states.take(s, nullptr, 100ms)) continue;
    collided = s.collided();
    cmd.header().stamp_ns(s.header().stamp_ns());
    cmd.header().seq(static_cast<uint64_t>(n++));
    ASSERT_TRUE(commands.write(cmd));
    steps.done(s.header().stamp_ns(), 1);
  }
  ASSERT_TRUE(collided) << dyn.err();
  EXPECT_EQ(dyn.wait(30s), 0) << dyn.err();
  EXPECT_NE(dyn.out().find("event: collision at"), std::string::npos) << dyn.out();
  msg::MissionEvent e;
  bool saw_collision = false;
  while (events.take(e, nullptr, 200ms)) {
    if (e.kind() == msg::MISSION_COLLISION) {
      saw_collision = true;
      EXPECT_NE(e.text().to_string().find("building"), std::string::npos) << e.text().to_string();
      EXPECT_GT(e.position_m().y(), 1.0);   // it went north
      EXPECT_LT(e.position_m().y(), 12.0);  // and hit the first facade
    }
  }
  EXPECT_TRUE(saw_collision);
}

TEST(Simulation, TheQuickStartScenarioRecordsEveryStateAndFrame) {
  // deploy/uav/launch.pbtxt, the main job of the README, as `deploy/run.sh demo` runs it.
  DomainLease d;
  const std::string root = temp_dir();
  Process launch(binary_path("argus"), {"launch", std::string(ARGUS_SOURCE_DIR) + "/deploy/uav/launch.pbtxt",
                                        "--domain", d.str(), "--run-root", root});
  ASSERT_EQ(launch.wait(180s), 0) << launch.out() << launch.err();
  std::string file;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (e.path().filename() == "uav.mcap") file = e.path().string();
  }
  ASSERT_FALSE(file.empty()) << "no uav.mcap in the run folder\n" << launch.out();
  EXPECT_EQ(recorded_payloads(file, topics::kVehicleState).size(), 301u);  // 12 s at 25 Hz + t = 0
  EXPECT_EQ(recorded_payloads(file, topics::kCameraImage).size(), 301u);
  EXPECT_EQ(recorded_payloads(file, topics::kMissionEvent).size(), 1u);   // the take-off
}

TEST(Simulation, PlazaCameraPublishesPeopleTruthWithEachFrameStamp) {
  DomainLease d;
  dds::ParticipantOptions po;
  po.domain_id = d.id();
  po.name = "test";
  dds::Participant p(po);
  dds::Reader<msg::ImagePubSubType> images(p, topics::kCameraImage, qos::kImageStream, dds::ReaderOptions{64});
  dds::Reader<msg::PeopleTruthPubSubType> truth(p, topics::kTruthPeople, qos::kStateStream, dds::ReaderOptions{64});
  dds::Reader<msg::TargetTruthPubSubType> target(p, topics::kTruthTarget, qos::kStateStream, dds::ReaderOptions{64});
  Process cam(binary_path("argus-camera"),
              {"--domain", d.str(), "--source", "synthetic:plaza_wide", "--frames", "20", "--rate", "20",
               "--wait-subscribers", "1", "--set", "world_camera.width_px=160", "--set",
               "world_camera.height_px=120", "--set", "world.target_id=3"});
  std::set<int64_t> image_stamps;
  std::vector<msg::PeopleTruth> truths;
  msg::Image im;
  msg::PeopleTruth t;
  msg::TargetTruth tt;
  std::vector<msg::TargetTruth> targets;
  ASSERT_TRUE(eventually([&] {
    while (images.take(im)) image_stamps.insert(im.header().stamp_ns());
    while (truth.take(t)) truths.push_back(t);
    while (target.take(tt)) targets.push_back(tt);
    return image_stamps.size() >= 20 && truths.size() >= 15 && targets.size() >= 15;
  }, 30s)) << image_stamps.size() << " images, " << truths.size() << " truths, " << targets.size() << " targets\n"
           << cam.err();
  for (const auto& m : targets) {
    EXPECT_EQ(m.id(), 3u);
    EXPECT_EQ(image_stamps.count(m.header().stamp_ns()), 1u) << "a target truth without its frame";
  }
  EXPECT_EQ(cam.wait(20s), 0) << cam.err();
  for (const auto& m : truths) {
    EXPECT_EQ(image_stamps.count(m.header().stamp_ns()), 1u) << "a truth without its frame";
    ASSERT_EQ(m.people().size(), 6u);  // the default plaza's six walkers
    std::set<uint32_t> ids;
    for (const auto& person : m.people()) {
      ids.insert(person.id());
      EXPECT_LT(std::abs(person.position_m().x()), 20.0);  // inside the 40 x 30 m walls
      EXPECT_LT(std::abs(person.position_m().y()), 15.0);
    }
    EXPECT_EQ(ids, (std::set<uint32_t>{1, 2, 3, 4, 5, 6}));
  }
  // They walk: positions change between the first and the last frame.
  EXPECT_NE(truths.front().people()[0].position_m().x(), truths.back().people()[0].position_m().x());
}

TEST(Simulation, StereoHeadEyesAreRenderedFromEveryHeadStateAndFollowItsCommands) {
  // argus-dynamics with the head alone (on a 3 m pole at the plaza's south edge, facing north),
  // argus-camera rendering both eyes; this test is the gaze controller: every head state it
  // answers with a position command (pan 20 deg left, tilt 10 deg down, verged on 8 m, zoom
  // 25 mm) and its StepDone. Both are lockstep services of the dynamics' clock.
  DomainLease d;
  dds::ParticipantOptions po;
  po.domain_id = d.id();
  po.name = "gaze";
  dds::Participant p(po);
  dds::StatusPublisher status(p, "gaze", 0.2);
  dds::Reader<msg::HeadStatePubSubType> heads(p, topics::kHeadState, qos::kLossless, dds::ReaderOptions{4096});
  dds::Reader<msg::ImagePubSubType> left(p, "head/left/image", qos::kLossless, dds::ReaderOptions{4096});
  dds::Reader<msg::ImagePubSubType> right(p, "head/right/image", qos::kLossless, dds::ReaderOptions{4096});
  dds::Reader<msg::CameraInfoPubSubType> right_info(p, "head/right/camera_info", qos::kLossless,
                                                    dds::ReaderOptions{4096});
  dds::Writer<msg::HeadCommandPubSubType> commands(p, topics::kHeadCommand, qos::kLossless);
  dds::StepReporter steps(p, "gaze", true);
  status.set_state(msg::SERVICE_READY, "test gaze controller");
  Process cam(binary_path("argus-camera"),
              {"--domain", d.str(), "--set", "name=eyes", "--source", "synthetic:stereo_head", "--set",
               "dds.time_mode=LOCKSTEP", "--set", "qos_profile=lossless", "--set", "image_topic=head/left/image",
               "--set", "world_camera.width_px=160", "--set", "world_camera.height_px=120", "--wait-subscribers",
               "1"});
  // The camera waits (before READY, which the dynamics waits for) until both eyes' image
  // writers have matched this test's readers: frame 0 of each eye finds them.
  Process dyn(binary_path("argus-dynamics"),
              {"--domain", d.str(), "--duration", "2", "--set", "dds.time_mode=LOCKSTEP", "--lockstep", "eyes",
               "--lockstep", "gaze", "--set", "quadrotor=false", "--set", "head.y_m=-14", "--set", "head.z_m=3",
               "--set", "head.yaw_deg=90", "--set", "world.scene=PLAZA"});
  msg::HeadCommand cmd;
  cmd.mode(msg::JOINT_POSITION);
  cmd.pan(20 * M_PI / 180);
  cmd.tilt(-10 * M_PI / 180);
  cmd.vergence_left(std::atan2(0.1397, 8.0));
  cmd.vergence_right(std::atan2(0.1397, 8.0));
  cmd.zoom_mm(25.0);
  cmd.focus_m(NAN);     // leave as is
  cmd.aperture_f(NAN);
  std::vector<msg::HeadState> states;
  msg::HeadState h;
  const auto deadline = std::chrono::steady_clock::now() + 90s;
  while (dyn.running() && std::chrono::steady_clock::now() < deadline) {
    if (!heads.take(h, nullptr, 100ms)) continue;
    states.push_back(h);
    cmd.header().stamp_ns(h.header().stamp_ns());
    ASSERT_TRUE(commands.write(cmd));
    steps.done(h.header().stamp_ns(), 1);
  }
  ASSERT_EQ(dyn.wait(30s), 0) << dyn.err() << "\ncamera:\n" << cam.err();
  EXPECT_NE(dyn.out().find("51 head states"), std::string::npos) << dyn.out();  // 2 s at 25 Hz + t = 0
  cam.signal(SIGINT);
  EXPECT_EQ(cam.wait(20s), 0) << cam.err();
  ASSERT_EQ(states.size(), 51u);
  // The head got there within the limits of its joints (180 deg/s: well inside 2 s).
  EXPECT_NEAR(states.back().pan_rad(), 20 * M_PI / 180, 1e-6);
  EXPECT_NEAR(states.back().tilt_rad(), -10 * M_PI / 180, 1e-6);
  EXPECT_NEAR(states.back().zoom_mm(), 25.0, 0.01);
  // The eye poses follow the joints: the left eye looks 20 deg left of north, 10 deg down.
  const Eigen::Vector3d axis = convert::from_msg(states.back().T_world_left_camera()).linear().col(2);
  EXPECT_LT(axis.z(), -0.1);
  EXPECT_LT(axis.x(), -0.2);
  // One left and one right image per head state, with its stamp; the eyes see differently.
  std::map<int64_t, std::vector<uint8_t>> l, r;
  msg::Image im;
  while (left.take(im, nullptr, 200ms)) l[im.header().stamp_ns()] = im.data();
  while (right.take(im, nullptr, 200ms)) r[im.header().stamp_ns()] = im.data();
  ASSERT_EQ(l.size(), 51u);
  ASSERT_EQ(r.size(), 51u);
  for (const auto& s : states) {
    ASSERT_EQ(l.count(s.header().stamp_ns()), 1u);
    ASSERT_EQ(r.count(s.header().stamp_ns()), 1u);
  }
  EXPECT_NE(l.rbegin()->second, r.rbegin()->second);
  EXPECT_NE(l.begin()->second, l.rbegin()->second);  // the head turned
  // The focal length follows the zoom: 25 mm on an 8.8 mm wide sensor, 160 px wide.
  msg::CameraInfo info, last;
  while (right_info.take(info, nullptr, 200ms)) last = info;
  EXPECT_NEAR(last.fx_px(), 25.0 * 160 / 8.8, 0.1);
}

TEST(Simulation, BadDynamicsConfigIsAUsageError) {
  Process dyn(binary_path("argus-dynamics"), {"--set", "state_rate_hz=7"});
  EXPECT_EQ(dyn.wait(30s), 2);
  EXPECT_NE(dyn.err().find("must be a whole number"), std::string::npos) << dyn.err();
  Process dyn2(binary_path("argus-dynamics"), {"--lockstep", "camera"});
  EXPECT_EQ(dyn2.wait(30s), 2);
  EXPECT_NE(dyn2.err().find("LOCKSTEP"), std::string::npos) << dyn2.err();
  Process dyn3(binary_path("argus-dynamics"), {"--set", "quadrotor=false"});
  EXPECT_EQ(dyn3.wait(30s), 2);
  EXPECT_NE(dyn3.err().find("nothing to simulate"), std::string::npos) << dyn3.err();
  Process dyn4(binary_path("argus-dynamics"), {"--set", "head.initial_tilt_deg=80"});
  EXPECT_EQ(dyn4.wait(30s), 2);
  EXPECT_NE(dyn4.err().find("outside the head's joint limits"), std::string::npos) << dyn4.err();
}

}  // namespace
}  // namespace argus::test
