// Middlebury .flo files and the colour wheel.

#include "common/vision/flow_io.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/core/error.hpp"
#include "common/vision/flow_color.hpp"

namespace argus::vision {
namespace {

namespace fs = std::filesystem;

class FloFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("argus_flo_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  fs::path dir_;
};

TEST_F(FloFile, RoundTripsAFieldBitForBit) {
  cv::Mat flow(7, 11, CV_32FC2);
  cv::randu(flow, -50.0, 50.0);
  write_flo(path("a.flo"), flow);
  EXPECT_EQ(fs::file_size(path("a.flo")), 12u + 7u * 11u * 8u);
  const cv::Mat back = read_flo(path("a.flo"));
  ASSERT_EQ(back.type(), CV_32FC2);
  ASSERT_EQ(back.size(), flow.size());
  EXPECT_EQ(cv::norm(back, flow, cv::NORM_INF), 0.0);
}

TEST_F(FloFile, HasTheMiddleburyHeader) {
  write_flo(path("h.flo"), cv::Mat(3, 5, CV_32FC2, cv::Scalar(1.0, 2.0)));
  std::ifstream in(path("h.flo"), std::ios::binary);
  char tag[4];
  int32_t w = 0, h = 0;
  in.read(tag, 4);
  in.read(reinterpret_cast<char*>(&w), 4);
  in.read(reinterpret_cast<char*>(&h), 4);
  EXPECT_EQ(std::string(tag, 4), "PIEH");
  EXPECT_EQ(w, 5);
  EXPECT_EQ(h, 3);
}

TEST_F(FloFile, RejectsMissingForeignAndTruncatedFiles) {
  auto expect_usage = [](const std::string& p, const char* what) {
    try {
      (void)read_flo(p);
      ADD_FAILURE() << what << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kUsage) << what;
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "the message names the file";
    }
  };
  expect_usage(path("missing.flo"), "missing");
  std::ofstream(path("text.flo")) << "hello, this is not a flow file";
  expect_usage(path("text.flo"), "foreign");
  write_flo(path("t.flo"), cv::Mat(10, 10, CV_32FC2, cv::Scalar(0, 0)));
  fs::resize_file(path("t.flo"), 12 + 9 * 80);
  expect_usage(path("t.flo"), "truncated");
  EXPECT_THROW(write_flo(path("x.flo"), cv::Mat(3, 3, CV_32FC1)), Error);
  EXPECT_THROW(write_flo((dir_ / "no" / "such" / "dir.flo").string(), cv::Mat(3, 3, CV_32FC2)), Error);
}

TEST(FlowColour, WheelHasTheMiddleburyColoursAtItsStops) {
  const auto w = middlebury_colour_wheel();
  ASSERT_EQ(w.size(), 55u);
  EXPECT_EQ(w[0], cv::Vec3b(255, 0, 0));    // red
  EXPECT_EQ(w[15], cv::Vec3b(255, 255, 0));  // yellow
  EXPECT_EQ(w[21], cv::Vec3b(0, 255, 0));    // green
  EXPECT_EQ(w[25], cv::Vec3b(0, 255, 255));  // cyan
  EXPECT_EQ(w[36], cv::Vec3b(0, 0, 255));    // blue
  EXPECT_EQ(w[49], cv::Vec3b(255, 0, 255));  // magenta
}

TEST(FlowColour, DirectionGivesHueAndMagnitudeSaturation) {
  // Middlebury convention: motion to the right (+u) is red... to the left is cyan-ish, BGR out.
  const cv::Vec3b right = flow_colour(1.0f, 0.0f, 1.0f);
  EXPECT_GT(right[2], 200);  // red high
  const cv::Vec3b left = flow_colour(-1.0f, 0.0f, 1.0f);
  EXPECT_LT(left[2], 60);
  EXPECT_GT(left[0], 150);
  EXPECT_EQ(flow_colour(0.0f, 0.0f, 1.0f), cv::Vec3b(255, 255, 255));  // no motion: white
  const cv::Vec3b half = flow_colour(0.5f, 0.0f, 1.0f);
  EXPECT_GT(half[0], right[0]);  // less saturated
  const cv::Vec3b over = flow_colour(2.0f, 0.0f, 1.0f);
  EXPECT_LT(over[2], right[2]);  // beyond the radius: darker
  EXPECT_EQ(flow_colour(std::nanf(""), 0.0f, 1.0f), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(flow_colour(2e9f, 0.0f, 1.0f), cv::Vec3b(0, 0, 0));
}

TEST(FlowColour, ImageUsesTheLargestMagnitudeByDefault) {
  cv::Mat flow(2, 2, CV_32FC2, cv::Scalar(0, 0));
  flow.at<cv::Vec2f>(0, 0) = {4.0f, 0.0f};
  flow.at<cv::Vec2f>(1, 1) = {0.0f, 2.0f};
  const cv::Mat img = flow_to_colour(flow);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), flow_colour(4.0f, 0.0f, 4.0f));
  EXPECT_EQ(img.at<cv::Vec3b>(1, 1), flow_colour(0.0f, 2.0f, 4.0f));
  EXPECT_EQ(flow_to_colour(cv::Mat(3, 3, CV_32FC2, cv::Scalar(0, 0))).at<cv::Vec3b>(1, 1), cv::Vec3b(255, 255, 255));
}

}  // namespace
}  // namespace argus::vision
