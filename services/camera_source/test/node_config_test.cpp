// The mapping from config to core parameters and the summary line.

#include <gtest/gtest.h>

#include "common/config/loader.hpp"
#include "services/camera_source/node.hpp"

namespace argus::camera {
namespace {

config::CameraSourceConfig parse(const std::string& text) {
  config::CameraSourceConfig cfg;
  config::parse_text(text, "test", &cfg);
  return cfg;
}

TEST(CameraConfig, CameraInfoTopicIsTheImageTopicsSibling) {
  EXPECT_EQ(camera_info_topic_for(parse("image_topic: 'cam/left/image'")), "cam/left/camera_info");
  EXPECT_EQ(camera_info_topic_for(parse("image_topic: 'image'")), "camera_info");
  EXPECT_EQ(camera_info_topic_for(parse("camera_info_topic: 'x/info'")), "x/info");
  EXPECT_EQ(camera_info_topic_for(parse("")), "camera/camera_info");
}

TEST(CameraConfig, MapsToCoreParameters) {
  const auto cfg = parse(
      "output { width_px: 320 height_px: 240 encoding: MONO8 }\n"
      "moving_texture { vx_px_per_frame: 2 rotation_deg_per_frame: 1 colour: false }\n"
      "intrinsics { hfov_deg: 90 distortion: [0.5] }\n");
  const FrameFormat f = frame_format(cfg);
  EXPECT_EQ(f.width_px, 320);
  EXPECT_EQ(f.encoding, Encoding::kMono8);
  const SourceParams s = source_params(cfg);
  EXPECT_DOUBLE_EQ(s.moving_texture.vx_px_per_frame, 2);
  EXPECT_NEAR(s.moving_texture.rotation_rad_per_frame, 0.017453292519943295, 1e-15);
  EXPECT_FALSE(s.moving_texture.colour);
  const IntrinsicsParams k = intrinsics_params(cfg);
  EXPECT_NEAR(k.hfov_rad, 1.5707963267948966, 1e-15);
  EXPECT_DOUBLE_EQ(k.distortion[0], 0.5);
  EXPECT_DOUBLE_EQ(k.distortion[1], 0.0);
}

TEST(CameraSummary, SaysWhatHappened) {
  RunSummary s;
  s.published = 391;
  s.failed = 2;
  s.announced = 795;
  s.elapsed_s = 2.0;
  s.last_format = "768x576 bgr8";
  const std::string line = format_summary("argus-camera", s);
  EXPECT_NE(line.find("published 391 frames (768x576 bgr8)"), std::string::npos) << line;
  EXPECT_NE(line.find("2 failed to decode"), std::string::npos) << line;
  EXPECT_NE(line.find("stream ended after 393 of 795 announced frames"), std::string::npos) << line;
  s.published = 793;
  EXPECT_EQ(format_summary("argus-camera", s).find("ended after"), std::string::npos);
}

}  // namespace
}  // namespace argus::camera
