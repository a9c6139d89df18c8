// argus-gaze fed bad input over real DDS, in LOCKSTEP (issue 22 §4): this test stands in for the
// head plant, the stereo camera and the surveillance tracker, one stamp at a time. Each bad
// input must give a clear log line, a count in the service's status, the answer the lockstep
// master waits for (a head command and a StepDone of that stamp), and the service goes on.

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <optional>
#include <random>

#include "argus/msg/gazePubSubTypes.h"
#include "argus/msg/headPubSubTypes.h"
#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "argus/msg/systemPubSubTypes.h"
#include "binocular_tracker.pb.h"
#include "common/convert/geometry.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "common/kinematics/pan_tilt_head.hpp"
#include "services/binocular_tracker/config.hpp"
#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"
#include "tests/support/stand_in.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

constexpr int kWidth = 160, kHeight = 120;
int64_t stamp_of(int k) { return 1'000'000'000 + int64_t{k} * 40'000'000; }  // 25 Hz from t = 1 s

// The stand-in: writers of every input of argus-gaze, readers of its answers.
class GazeNodeInput : public ::testing::Test {
 protected:
  void start(bool cues) {
    std::vector<std::string> args{"--domain", d_.str(), "--set", "dds.time_mode=LOCKSTEP", "--set",
                                  "sync_timeout_s=0.5", "--set", "dds.status_period_s=0.1", "--set", "fovea_topic="};
    if (!cues) args.insert(args.end(), {"--set", "tracks_topic=", "--set", "zone_event_topic="});
    gaze_.emplace(binary_path("argus-gaze"), args);
    ASSERT_TRUE(eventually([&] { return gaze_->err().find("gaze on") != std::string::npos; }, 30s)) << gaze_->err();
    ASSERT_TRUE(left_.image.wait_for_matched(1, 30s)) << gaze_->err();
    ASSERT_TRUE(right_.image.wait_for_matched(1, 30s));
    ASSERT_TRUE(left_.info.wait_for_matched(1, 30s));
    ASSERT_TRUE(right_.info.wait_for_matched(1, 30s));
    ASSERT_TRUE(head_.wait_for_matched(1, 30s));
    ASSERT_TRUE(commands_.wait_for_matched(1, 30s));
    ASSERT_TRUE(steps_.wait_for_matched(1, 30s));
    if (cues) {
      ASSERT_TRUE(tracks_.wait_for_matched(1, 30s));
      ASSERT_TRUE(events_.wait_for_matched(1, 30s));
    }
  }

  msg::HeadState head_state(int k) const {
    msg::HeadState h;
    h.header().stamp_ns(stamp_of(k));
    h.header().seq(static_cast<uint32_t>(k));
    h.step(static_cast<uint64_t>(k));
    h.zoom_mm(25.0);
    h.focus_m(5.0);
    h.aperture_f(4.0);
    // The eye poses of the head argus-gaze is configured with (its defaults): the node checks them.
    const kinematics::EyePoses eyes = kinematics::eye_poses(geometry_, kinematics::HeadAngles{});
    h.T_world_left_camera(convert::to_msg(eyes.T_world_left_camera));
    h.T_world_right_camera(convert::to_msg(eyes.T_world_right_camera));
    return h;
  }

  msg::Image image(int k, uint32_t seed) const {
    msg::Image m;
    m.header().stamp_ns(stamp_of(k));
    m.header().seq(static_cast<uint32_t>(k));
    m.width_px(kWidth);
    m.height_px(kHeight);
    m.step_bytes(kWidth);
    m.encoding("mono8");
    std::mt19937 rng(seed);  // a fixed texture: the same scene in every frame
    m.data().resize(size_t{kWidth} * kHeight);
    for (auto& b : m.data()) b = static_cast<uint8_t>(rng() & 0xff);
    return m;
  }

  msg::CameraInfo info(int k) const {
    msg::CameraInfo c;
    c.header().stamp_ns(stamp_of(k));
    c.width_px(kWidth);
    c.height_px(kHeight);
    c.fx_px(200);
    c.fy_px(200);
    c.cx_px(kWidth / 2.0);
    c.cy_px(kHeight / 2.0);
    return c;
  }

  // One stereo frame; `left`/`head` may be replaced, `with_right` false leaves the right eye out.
  void send(int k, std::optional<msg::Image> left = std::nullopt, std::optional<msg::HeadState> head = std::nullopt,
            bool with_right = true) {
    ASSERT_TRUE(head_.write(head ? *head : head_state(k)));
    ASSERT_TRUE(left_.info.write(info(k)));
    ASSERT_TRUE(left_.image.write(left ? *left : image(k, 1)));
    if (with_right) {
      ASSERT_TRUE(right_.info.write(info(k)));
      ASSERT_TRUE(right_.image.write(image(k, 2)));
    }
  }

  // The StepDone and the head command of stamp k: the lockstep master's answer.
  void expect_answered(int k) {
    msg::StepDone done;
    ASSERT_TRUE(steps_.take(done, nullptr, 20s)) << "no StepDone for frame " << k << "\n" << gaze_->err();
    EXPECT_EQ(done.header().stamp_ns(), stamp_of(k));
    bool commanded = false;
    msg::HeadCommand c;
    while (commands_.take(c, nullptr, 1s)) {
      EXPECT_TRUE(std::isfinite(c.pan()) && std::isfinite(c.tilt())) << "frame " << k;
      if (c.header().stamp_ns() >= stamp_of(k)) {
        commanded = true;
        break;
      }
    }
    EXPECT_TRUE(commanded) << "no head command for frame " << k;
  }

  // A status of argus-gaze that shows `input_errors` (published every 0.1 s).
  std::optional<msg::ServiceStatus> status_with_errors(uint64_t input_errors) {
    return status_with_input_errors(status_, "gaze", input_errors);
  }

  DomainLease d_;
  dds::Participant p_{stand_in_options(d_.id())};
  struct Eye {
    dds::Writer<msg::ImagePubSubType> image;
    dds::Writer<msg::CameraInfoPubSubType> info;
  };
  Eye left_{{p_, topics::kHeadLeftImage, qos::kLossless},
            {p_, topics::camera_info_sibling(topics::kHeadLeftImage), qos::kLossless}};
  Eye right_{{p_, topics::kHeadRightImage, qos::kLossless},
             {p_, topics::camera_info_sibling(topics::kHeadRightImage), qos::kLossless}};
  dds::Writer<msg::HeadStatePubSubType> head_{p_, topics::kHeadState, qos::kLossless};
  dds::Writer<msg::TrackListPubSubType> tracks_{p_, topics::kSurveillanceTracks, qos::kLossless};
  dds::Writer<msg::ZoneEventPubSubType> events_{p_, topics::kSurveillanceZoneEvent, qos::kLossless};
  dds::Reader<msg::HeadCommandPubSubType> commands_{p_, topics::kHeadCommand, qos::kLossless,
                                                     dds::ReaderOptions{4096}};
  dds::Reader<msg::GazeStatusPubSubType> gaze_status_{p_, topics::kGazeStatus, qos::kLossless,
                                                       dds::ReaderOptions{4096}};
  dds::Reader<msg::StepDonePubSubType> steps_{p_, topics::kStepDone, qos::kLossless, dds::ReaderOptions{4096}};
  dds::Reader<msg::ServiceStatusPubSubType> status_{p_, topics::kServiceStatus, qos::kStatus,
                                                     dds::ReaderOptions{256}};
  kinematics::PanTiltHeadGeometry geometry_ = gaze::head_geometry_of(config::BinocularTrackerConfig{});
  std::optional<Process> gaze_;
};

TEST_F(GazeNodeInput, AShortImageNaNJointsAndAHalfPairAreCountedAnsweredAndTheNodeGoesOn) {
  start(/*cues=*/false);
  send(0);
  expect_answered(0);
  msg::Image short_left = image(1, 1);  // says 160x120 mono8, carries 10 bytes
  short_left.data().assign(10, 7);
  send(1, short_left);
  expect_answered(1);
  msg::HeadState nan_head = head_state(2);
  nan_head.pan_rad(std::nan(""));
  send(2, std::nullopt, nan_head);
  expect_answered(2);
  send(3, std::nullopt, std::nullopt, /*with_right=*/false);  // the right eye never comes
  expect_answered(3);
  send(4);
  expect_answered(4);

  const auto st = status_with_errors(3);
  ASSERT_TRUE(st) << gaze_->err();
  EXPECT_EQ(st->input_errors(), 3u);
  EXPECT_EQ(st->state(), msg::SERVICE_RUNNING);
  // The good frames after the bad ones were tracked: frame_ok again.
  msg::GazeStatus g, last;
  while (gaze_status_.take(g, nullptr, 200ms)) last = g;
  EXPECT_EQ(last.header().stamp_ns(), stamp_of(4));
  EXPECT_TRUE(last.frame_ok());

  gaze_->signal(SIGINT);
  ASSERT_EQ(gaze_->wait(30s), 0) << gaze_->err();
  const std::string err = gaze_->err();
  EXPECT_NE(err.find("left: data has 10 B"), std::string::npos) << err;
  EXPECT_NE(err.find("the tracker refused its input"), std::string::npos) << err;
  EXPECT_NE(err.find("goes on without all its parts"), std::string::npos) << err;
  EXPECT_NE(gaze_->out().find("3 bad frames"), std::string::npos) << gaze_->out();
  EXPECT_NE(gaze_->out().find("1 frames without all their parts"), std::string::npos) << gaze_->out();
}

msg::TrackList track_list(int k, uint32_t zone_events, std::optional<uint64_t> track_id) {
  msg::TrackList l;
  l.header().stamp_ns(stamp_of(k));
  l.frame_index(static_cast<uint64_t>(k));
  l.zone_events(zone_events);
  if (track_id) {
    msg::Track t;
    t.id(*track_id);
    t.state(msg::TRACK_CONFIRMED);
    t.has_ground(true);
    t.ground_m().x(6.0);  // 6 m in front of the head (its default pose looks along +x)
    t.ground_m().y(0.0);
    l.tracks().push_back(t);
    l.confirmed(1);
  }
  return l;
}

msg::ZoneEvent intrusion(int k, uint64_t track_id) {
  msg::ZoneEvent e;
  e.header().stamp_ns(stamp_of(k));
  e.kind(msg::ZONE_INTRUSION);
  e.track_id(track_id);
  e.area_name("test");
  return e;
}

TEST_F(GazeNodeInput, AnIntrusionOfATrackThatNeverExistedDoesNotStarveARealIntruder) {
  start(/*cues=*/true);
  // Frame 0: an intrusion naming track 99, which the track list of that stamp does not have.
  ASSERT_TRUE(tracks_.write(track_list(0, 1, std::nullopt)));
  ASSERT_TRUE(events_.write(intrusion(0, 99)));
  send(0);
  expect_answered(0);
  // From frame 1: track 5, really there, intrudes.
  constexpr int kFrames = 8;
  for (int k = 1; k < kFrames; ++k) {
    ASSERT_TRUE(tracks_.write(track_list(k, k == 1 ? 1 : 0, 5)));
    if (k == 1) {
      ASSERT_TRUE(events_.write(intrusion(1, 5)));
    }
    send(k);
    expect_answered(k);
  }
  msg::GazeStatus g;
  std::optional<msg::GazeStatus> cued;
  while (gaze_status_.take(g, nullptr, 200ms)) {
    if (!cued && g.track_id() == 5) cued = g;
  }
  ASSERT_TRUE(cued) << "the real intruder was never cued\n" << gaze_->err();
  EXPECT_NE(cued->state(), msg::GAZE_WAITING);
  const auto st = status_with_errors(1);
  ASSERT_TRUE(st) << gaze_->err();
  EXPECT_EQ(st->input_errors(), 1u);

  gaze_->signal(SIGINT);
  ASSERT_EQ(gaze_->wait(30s), 0) << gaze_->err();
  EXPECT_NE(gaze_->err().find("names track 99, which the track list of that stamp does not have"), std::string::npos)
      << gaze_->err();
  EXPECT_NE(gaze_->out().find("1 intrusions of unknown tracks ignored"), std::string::npos) << gaze_->out();
}

}  // namespace
}  // namespace argus::test
