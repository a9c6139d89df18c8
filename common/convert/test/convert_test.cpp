#include <gtest/gtest.h>

#include "common/convert/geometry.hpp"
#include "common/convert/image.hpp"

namespace argus::convert {
namespace {

cv::Mat pattern(int rows, int cols, int type) {
  cv::Mat m(rows, cols, type);
  cv::randu(m, 0, 255);
  return m;
}

TEST(ImageConvert, RoundTripKeepsEveryByte) {
  for (const auto& [encoding, type] : {std::pair{"bgr8", CV_8UC3}, std::pair{"mono8", CV_8UC1}}) {
    const cv::Mat in = pattern(48, 64, type);
    msg::Image m;
    to_msg(in, encoding, m);
    EXPECT_EQ(m.width_px(), 64u);
    EXPECT_EQ(m.height_px(), 48u);
    EXPECT_EQ(m.step_bytes(), 64u * in.elemSize());
    std::string error;
    const cv::Mat out = view(m, &error);
    ASSERT_FALSE(out.empty()) << error;
    EXPECT_EQ(cv::norm(in, out, cv::NORM_INF), 0.0) << encoding;
  }
}

TEST(ImageConvert, StridedInputIsPacked) {
  const cv::Mat big = pattern(40, 80, CV_8UC3);
  const cv::Mat roi = big(cv::Rect(5, 3, 30, 20));  // not continuous
  ASSERT_FALSE(roi.isContinuous());
  msg::Image m;
  to_msg(roi, "bgr8", m);
  EXPECT_EQ(m.data().size(), 30u * 20u * 3u);
  std::string error;
  EXPECT_EQ(cv::norm(roi, view(m, &error), cv::NORM_INF), 0.0);
}

TEST(ImageConvert, BufferIsReusedAcrossFrames) {
  msg::Image m;
  to_msg(pattern(48, 64, CV_8UC3), "bgr8", m);
  const uint8_t* before = m.data().data();
  to_msg(pattern(48, 64, CV_8UC3), "bgr8", m);
  EXPECT_EQ(m.data().data(), before);  // no reallocation on the hot path
}

TEST(ImageConvert, InconsistentMessagesAreRejectedWithAReason) {
  msg::Image m;
  to_msg(pattern(4, 4, CV_8UC3), "bgr8", m);
  std::string error;

  msg::Image bad = m;
  bad.encoding("yuv422");
  EXPECT_TRUE(view(bad, &error).empty());
  EXPECT_NE(error.find("unknown encoding 'yuv422'"), std::string::npos);

  bad = m;
  bad.data().resize(10);
  EXPECT_TRUE(view(bad, &error).empty());
  EXPECT_NE(error.find("data has 10 B"), std::string::npos) << error;

  bad = m;
  bad.step_bytes(5);
  EXPECT_TRUE(view(bad, &error).empty());
  EXPECT_NE(error.find("shorter than a row"), std::string::npos) << error;

  bad = m;
  bad.width_px(0);
  EXPECT_TRUE(view(bad, &error).empty());
}

TEST(GeometryConvert, PoseRoundTrip) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.5, -2.0, 10.0);
  const Eigen::Isometry3d back = from_msg(to_msg(T));
  EXPECT_TRUE(back.matrix().isApprox(T.matrix(), 1e-12));
}

}  // namespace
}  // namespace argus::convert
