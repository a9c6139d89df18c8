// Motion detector: agreement with common/vision's seed-001 differencing, the running
// background, reduced resolution, bad frames, determinism.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <vector>

#include "common/core/error.hpp"
#include "common/vision/blobs.hpp"
#include "services/surveillance_tracker/core/detector.hpp"

namespace argus::surveillance {
namespace {

// A textured still background (smooth, so that the low-pass keeps it still) and a uniform
// bright rectangle of 24 x 60 px whose top-left corner is at (x, 200).
cv::Mat scene(int x, cv::Size size = {640, 480}) {
  cv::Mat img(size, CV_8UC3);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const auto v = static_cast<uint8_t>(60 + 20 * ((r / 16 + c / 16) % 2));
      img.at<cv::Vec3b>(r, c) = {v, v, v};
    }
  }
  if (x >= 0) cv::rectangle(img, cv::Rect(x, 200, 24, 60), cv::Scalar(200, 180, 220), cv::FILLED);
  return img;
}

DetectorParams frame_difference_only(int downscale) {
  DetectorParams p;
  p.downscale = downscale;
  p.background = false;
  p.differencing = vision::DifferencingParams{};  // blobs.hpp defaults
  return p;
}

TEST(MotionDetector, FirstFrameGivesNoBlobs) {
  MotionDetector d(DetectorParams{});
  std::vector<vision::Blob> blobs;
  EXPECT_TRUE(d.detect(scene(100), blobs));
  EXPECT_TRUE(blobs.empty());
}

TEST(MotionDetector, AgreesWithVisionDifferencingAtFullResolution) {
  // GIVEN the same params as common/vision's motion_mask (float) WHEN our 8-bit fused pass
  // runs at downscale 1 without background THEN the same blobs, within a pixel.
  const DetectorParams p = frame_difference_only(1);
  MotionDetector d(p);
  std::vector<vision::Blob> blobs;
  const cv::Mat a = scene(100), b = scene(108);
  d.detect(a, blobs);
  d.detect(b, blobs);
  const auto ref = vision::detect_moving_blobs(a, b, p.differencing);
  ASSERT_EQ(blobs.size(), ref.size());
  ASSERT_EQ(ref.size(), 2u);  // leading and trailing edge of a uniform rectangle
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_NEAR(blobs[i].centroid_px.x, ref[i].centroid_px.x, 1.0);
    EXPECT_NEAR(blobs[i].centroid_px.y, ref[i].centroid_px.y, 1.0);
    EXPECT_NEAR(blobs[i].bottom_px.y, ref[i].bottom_px.y, 1.0);
    EXPECT_NEAR(blobs[i].area_px, ref[i].area_px, 0.15 * ref[i].area_px);
  }
}

// Runs a still background for `still` frames, then the rectangle moving 3 px a frame. The
// rectangle is uniform: its inside does not change from frame to frame, so it must not stay
// longer than background_stable_frames on a pixel (8 frames here) or it becomes background.
std::vector<vision::Blob> run_background(int downscale, int still, int moving) {
  DetectorParams p;
  p.downscale = downscale;
  p.background_stable_frames = 20;
  MotionDetector d(p);
  std::vector<vision::Blob> blobs;
  for (int k = 0; k < still; ++k) d.detect(scene(-1), blobs);
  for (int k = 0; k < moving; ++k) d.detect(scene(100 + 3 * k), blobs);
  return blobs;
}

TEST(MotionDetector, BackgroundGivesTheWholeSilhouetteAndItsFoot) {
  for (const int s : {1, 2, 4}) {
    const auto blobs = run_background(s, 25, 10);
    ASSERT_EQ(blobs.size(), 1u) << "downscale " << s;
    const auto& b = blobs[0];
    const int x = 100 + 3 * 9;  // last rectangle: x .. x + 23, y 200 .. 259
    EXPECT_NEAR(b.bounding_box.x, x, 2 * s) << "downscale " << s;
    EXPECT_NEAR(b.bounding_box.y, 200, 2 * s) << "downscale " << s;
    EXPECT_NEAR(b.bounding_box.height, 60, 3 * s) << "downscale " << s;
    EXPECT_NEAR(b.bottom_px.y, 259, 1.0 * s) << "downscale " << s;
    EXPECT_NEAR(b.bottom_px.x, x + 11.5, 2.0 * s) << "downscale " << s;
    EXPECT_NEAR(b.centroid_px.y, 229.5, 2.0 * s) << "downscale " << s;
    // The low-pass widens it more at a lower resolution.
    EXPECT_NEAR(b.area_px, 24 * 60, (0.25 + 0.1 * s) * 24 * 60) << "downscale " << s;
  }
}

TEST(MotionDetector, ATargetPresentAtTheStartLeavesNoGhost) {
  DetectorParams p;
  p.background_stable_frames = 5;
  MotionDetector d(p);
  std::vector<vision::Blob> blobs;
  // Present from frame 0 at x = 100, then walks right 4 px a frame for 60 frames.
  for (int k = 0; k < 60; ++k) d.detect(scene(100 + 4 * k), blobs);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_GT(blobs[0].centroid_px.x, 300.0);  // the target, nothing where it started
}

TEST(MotionDetector, RejectsEmptyAndNon8BitFrames) {
  MotionDetector d(DetectorParams{});
  std::vector<vision::Blob> blobs;
  EXPECT_FALSE(d.detect(cv::Mat(), blobs));
  EXPECT_FALSE(d.detect(cv::Mat(48, 64, CV_32FC1, cv::Scalar(0)), blobs));
  EXPECT_FALSE(d.detect(cv::Mat(48, 64, CV_8UC2, cv::Scalar(0)), blobs));
  EXPECT_TRUE(d.detect(cv::Mat(48, 64, CV_8UC1, cv::Scalar(0)), blobs));
}

TEST(MotionDetector, SizeChangeRestarts) {
  MotionDetector d(DetectorParams{});
  std::vector<vision::Blob> blobs;
  d.detect(scene(100), blobs);
  d.detect(scene(110), blobs);
  EXPECT_FALSE(blobs.empty());
  EXPECT_TRUE(d.detect(scene(120, {320, 240}), blobs));
  EXPECT_TRUE(blobs.empty());  // first frame of the new size
  EXPECT_EQ(d.input_size(), cv::Size(320, 240));
  EXPECT_EQ(d.working_size(), cv::Size(160, 120));
}

TEST(MotionDetector, SameFramesGiveIdenticalBlobs) {
  DetectorParams p;
  MotionDetector a(p), b(p);
  std::vector<vision::Blob> ba, bb;
  for (int k = 0; k < 30; ++k) {
    const cv::Mat f = scene(50 + 5 * k);
    a.detect(f, ba);
    b.detect(f, bb);
    ASSERT_EQ(ba.size(), bb.size());
    for (std::size_t i = 0; i < ba.size(); ++i) {
      EXPECT_EQ(ba[i].centroid_px, bb[i].centroid_px);
      EXPECT_EQ(ba[i].bounding_box, bb[i].bounding_box);
    }
  }
  EXPECT_EQ(cv::norm(a.mask(), b.mask(), cv::NORM_INF), 0.0);
}

TEST(MotionDetector, RejectsBadParams) {
  DetectorParams p;
  p.downscale = 3;
  EXPECT_THROW(MotionDetector{p}, Error);
  p = DetectorParams{};
  p.differencing.close_px = 4;
  EXPECT_THROW(MotionDetector{p}, Error);
  p = DetectorParams{};
  p.frame_differencing = false;
  p.background = false;
  EXPECT_THROW(MotionDetector{p}, Error);
}

}  // namespace
}  // namespace argus::surveillance
