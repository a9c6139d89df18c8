// argus-nav fed bad input over real DDS, in LOCKSTEP (issue 22 §4): this test stands in for the
// vehicle and its camera, one stamp at a time. Each bad input must give a clear log line, a
// count in the service's status, the answer the lockstep master waits for (a command and a
// StepDone of that stamp), and the service goes on.

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <optional>
#include <random>

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/systemPubSubTypes.h"
#include "argus/msg/vehiclePubSubTypes.h"
#include "common/convert/geometry.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"
#include "tests/support/stand_in.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

constexpr uint32_t kWidth = 160, kHeight = 120;
int64_t stamp_of(int k) { return 1'000'000'000 + int64_t{k} * 50'000'000; }  // 20 Hz from t = 1 s

class NavNodeInput : public ::testing::Test {
 protected:
  void start(const std::vector<std::string>& more = {}) {
    std::vector<std::string> args{"--domain", d_.str(), "--set", "dds.time_mode=LOCKSTEP", "--set",
                                  "dds.status_period_s=0.1", "--set", "goal.x_m=100", "--set", "goal.y_m=0"};
    args.insert(args.end(), more.begin(), more.end());
    nav_.emplace(binary_path("argus-nav"), args);
    ASSERT_TRUE(images_.wait_for_matched(1, 30s)) << nav_->err();
    ASSERT_TRUE(infos_.wait_for_matched(1, 30s));
    ASSERT_TRUE(states_.wait_for_matched(1, 30s));
    ASSERT_TRUE(commands_.wait_for_matched(1, 30s));
    ASSERT_TRUE(steps_.wait_for_matched(1, 30s));
  }

  static msg::VehicleState state(int k) {
    msg::VehicleState s;
    s.header().stamp_ns(stamp_of(k));
    s.header().seq(static_cast<uint32_t>(k));
    s.step(static_cast<uint64_t>(k));
    s.T_world_body(convert::to_msg(Eigen::Isometry3d::Identity()));  // on the ground at the origin
    s.landed(true);
    return s;
  }
  static msg::Image image(int k, uint32_t width = kWidth, uint32_t height = kHeight) {
    msg::Image m;
    m.header().stamp_ns(stamp_of(k));
    m.header().seq(static_cast<uint32_t>(k));
    m.width_px(width);
    m.height_px(height);
    m.step_bytes(width);
    m.encoding("mono8");
    std::mt19937 rng(7);
    m.data().resize(size_t{width} * height);
    for (auto& b : m.data()) b = static_cast<uint8_t>(rng() & 0xff);
    return m;
  }
  static msg::CameraInfo info(int k) {
    msg::CameraInfo c;
    c.header().stamp_ns(stamp_of(k));
    c.width_px(kWidth);
    c.height_px(kHeight);
    c.fx_px(150);
    c.fy_px(150);
    c.cx_px(kWidth / 2.0);
    c.cy_px(kHeight / 2.0);
    return c;
  }
  // One frame as the camera sends it: the state it was rendered from, its info, the image.
  void send(int k, std::optional<msg::VehicleState> s = std::nullopt, std::optional<msg::Image> img = std::nullopt,
            bool with_info = true) {
    ASSERT_TRUE(states_.write(s ? *s : state(k)));
    if (with_info) {
      ASSERT_TRUE(infos_.write(info(k)));
    }
    ASSERT_TRUE(images_.write(img ? *img : image(k)));
  }
  // The command and the StepDone of stamp k (the answer the lockstep master waits for); the mode.
  msg::NavMode expect_answered(int k) {
    msg::StepDone done;
    EXPECT_TRUE(steps_.take(done, nullptr, 20s)) << "no StepDone for frame " << k << "\n" << nav_->err();
    EXPECT_EQ(done.header().stamp_ns(), stamp_of(k));
    msg::NavCommand c;
    EXPECT_TRUE(commands_.take(c, nullptr, 5s)) << "no command for frame " << k;
    EXPECT_EQ(c.header().stamp_ns(), stamp_of(k));
    EXPECT_TRUE(std::isfinite(c.yaw_ref_rad()) && std::isfinite(c.altitude_m())) << "frame " << k;
    return c.mode();
  }
  std::optional<msg::ServiceStatus> status_with_errors(uint64_t input_errors) {
    return status_with_input_errors(status_, "nav", input_errors);
  }

  DomainLease d_;
  dds::Participant p_{stand_in_options(d_.id())};
  dds::Writer<msg::ImagePubSubType> images_{p_, topics::kCameraImage, qos::kLossless};
  dds::Writer<msg::CameraInfoPubSubType> infos_{p_, topics::kCameraInfo, qos::kLossless};
  dds::Writer<msg::VehicleStatePubSubType> states_{p_, topics::kVehicleState, qos::kLossless};
  dds::Reader<msg::NavCommandPubSubType> commands_{p_, topics::kNavCommand, qos::kLossless, dds::ReaderOptions{4096}};
  dds::Reader<msg::StepDonePubSubType> steps_{p_, topics::kStepDone, qos::kLossless, dds::ReaderOptions{4096}};
  dds::Reader<msg::ServiceStatusPubSubType> status_{p_, topics::kServiceStatus, qos::kStatus,
                                                     dds::ReaderOptions{256}};
  std::optional<Process> nav_;
};

TEST_F(NavNodeInput, ANaNStateAShortImageAndAFrameOfTheWrongSizeAreHeldCountedAndTheNodeGoesOn) {
  start();
  send(0);
  expect_answered(0);
  msg::VehicleState nan_state = state(1);
  nan_state.euler_rpy_rad().z(std::nan(""));
  send(1, nan_state);
  EXPECT_EQ(expect_answered(1), msg::NAV_HOLD);
  msg::Image short_image = image(2);  // says 160x120 mono8, carries 10 bytes
  short_image.data().assign(10, 7);
  send(2, std::nullopt, short_image);
  EXPECT_EQ(expect_answered(2), msg::NAV_HOLD);
  send(3, std::nullopt, image(3, 80, 60));  // camera_info says 160x120
  EXPECT_EQ(expect_answered(3), msg::NAV_HOLD);
  send(4);
  expect_answered(4);

  const auto st = status_with_errors(3);
  ASSERT_TRUE(st) << nav_->err();
  EXPECT_EQ(st->input_errors(), 3u);
  nav_->signal(SIGINT);
  ASSERT_EQ(nav_->wait(30s), 0) << nav_->err();
  const std::string err = nav_->err();
  EXPECT_NE(err.find("its vehicle state has NaN/Inf values"), std::string::npos) << err;
  EXPECT_NE(err.find("data has 10 B"), std::string::npos) << err;
  EXPECT_NE(err.find("the frame is 80x60 px but camera_info on 'camera/camera_info' says 160x120"), std::string::npos)
      << err;
  EXPECT_NE(nav_->out().find("2 bad frames, 1 bad states"), std::string::npos) << nav_->out();
}

TEST_F(NavNodeInput, FramesBeforeAnyCameraInfoAreAnsweredWithHoldNotLeftWaiting) {
  // Without the answer a lockstep run would stall at its first frame.
  start({"--set", "camera_info_timeout_s=0.5"});
  send(0, std::nullopt, std::nullopt, /*with_info=*/false);
  EXPECT_EQ(expect_answered(0), msg::NAV_HOLD);
  send(1, std::nullopt, std::nullopt, /*with_info=*/false);
  EXPECT_EQ(expect_answered(1), msg::NAV_HOLD);
  send(2);  // the camera model arrives: frames are navigated again
  expect_answered(2);
  const auto st = status_with_errors(2);
  ASSERT_TRUE(st) << nav_->err();
  EXPECT_EQ(st->input_errors(), 2u);
  nav_->signal(SIGINT);
  ASSERT_EQ(nav_->wait(30s), 0) << nav_->err();
  EXPECT_NE(nav_->err().find("no camera_info on 'camera/camera_info' after 0."), std::string::npos) << nav_->err();
  EXPECT_NE(nav_->out().find("2 frames before any camera_info"), std::string::npos) << nav_->out();
}

}  // namespace
}  // namespace argus::test
