#include <gtest/gtest.h>

#include "services/camera_source/core/frame_format.hpp"
#include "services/camera_source/core/intrinsics.hpp"

namespace argus::camera {
namespace {

TEST(FrameFormat, KeepPublishesColourAsBgrAndGreyAsMono) {
  cv::Mat out;
  EXPECT_EQ(format_frame(cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 2, 3)), {}, out), "bgr8");
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(format_frame(cv::Mat(4, 6, CV_8UC1, cv::Scalar(9)), {}, out), "mono8");
  EXPECT_EQ(out.type(), CV_8UC1);
}

TEST(FrameFormat, ConvertsEncodingAndOrder) {
  const cv::Mat bgr(2, 2, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat out;
  FrameFormat f;
  f.encoding = Encoding::kRgb8;
  EXPECT_EQ(format_frame(bgr, f, out), "rgb8");
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
  f.encoding = Encoding::kMono8;
  EXPECT_EQ(format_frame(bgr, f, out), "mono8");
  EXPECT_EQ(out.type(), CV_8UC1);
  f.encoding = Encoding::kBgr8;
  EXPECT_EQ(format_frame(cv::Mat(2, 2, CV_8UC4, cv::Scalar(1, 2, 3, 4)), f, out), "bgr8");
  EXPECT_EQ(out.at<cv::Vec3b>(1, 1), cv::Vec3b(1, 2, 3));
}

TEST(FrameFormat, SixteenBitIsScaledToEightBit) {
  cv::Mat out;
  EXPECT_EQ(format_frame(cv::Mat(2, 2, CV_16UC1, cv::Scalar(65535)), {}, out), "mono8");
  EXPECT_EQ(out.at<uint8_t>(0, 0), 255);
}

TEST(FrameFormat, Resizes) {
  cv::Mat out;
  FrameFormat f;
  f.width_px = 32;
  f.height_px = 24;
  format_frame(cv::Mat(480, 640, CV_8UC3, cv::Scalar(5, 5, 5)), f, out);
  EXPECT_EQ(out.size(), cv::Size(32, 24));
  EXPECT_EQ(out.at<cv::Vec3b>(10, 10), cv::Vec3b(5, 5, 5));
}

TEST(FrameFormat, OutputDoesNotAliasTheInput) {
  cv::Mat in(4, 4, CV_8UC3, cv::Scalar(1, 1, 1));
  cv::Mat out;
  format_frame(in, {}, out);
  in.setTo(cv::Scalar(9, 9, 9));  // the source overwrites its buffer with the next frame
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 1, 1));
}

TEST(FrameFormat, EmptyOrUnsupportedInputThrows) {
  cv::Mat out;
  EXPECT_THROW(format_frame(cv::Mat(), {}, out), cv::Exception);
  EXPECT_THROW(format_frame(cv::Mat(2, 2, CV_32FC1), {}, out), cv::Exception);
  EXPECT_THROW(format_frame(cv::Mat(2, 2, CV_8UC2), {}, out), cv::Exception);
}

TEST(Intrinsics, FocalLengthFromHorizontalFieldOfView) {
  IntrinsicsParams p;
  p.hfov_rad = 1.5707963267948966;  // 90 degrees: fx = w / 2
  const Intrinsics k = make_intrinsics(p, 640, 480);
  EXPECT_NEAR(k.fx_px, 320.0, 1e-9);
  EXPECT_NEAR(k.fy_px, 320.0, 1e-9);
  EXPECT_DOUBLE_EQ(k.cx_px, 319.5);
  EXPECT_DOUBLE_EQ(k.cy_px, 239.5);
}

TEST(Intrinsics, ExplicitValuesWin) {
  IntrinsicsParams p;
  p.fx_px = 500;
  p.fy_px = 510;
  p.cx_px = 300;
  p.cy_px = 200;
  p.distortion = {0.1, 0.01, 0, 0, 0};
  const Intrinsics k = make_intrinsics(p, 640, 480);
  EXPECT_DOUBLE_EQ(k.fx_px, 500);
  EXPECT_DOUBLE_EQ(k.fy_px, 510);
  EXPECT_DOUBLE_EQ(k.cx_px, 300);
  EXPECT_DOUBLE_EQ(k.distortion[0], 0.1);
}

}  // namespace
}  // namespace argus::camera
