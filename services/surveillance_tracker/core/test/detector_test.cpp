// Motion detector: agreement with common/vision's seed-001 differencing, the running
// background, reduced resolution, bad frames, determinism.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <span>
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
// rectangle is uniform: its inside does not change from frame to frame, and the selective
// update must not learn it (frame differencing alone sees only its two edges).
std::vector<vision::Blob> run_background(int downscale, int still, int moving) {
  DetectorParams p;
  p.downscale = downscale;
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
  p.background_absorb_frames = 5;
  MotionDetector d(p);
  std::vector<vision::Blob> blobs;
  // Present from frame 0 at x = 100, then walks right 4 px a frame for 60 frames.
  for (int k = 0; k < 60; ++k) d.detect(scene(100 + 4 * k), blobs);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_GT(blobs[0].centroid_px.x, 300.0);  // the target, nothing where it started
}

// The rectangle of scene() scaled by `gain` with the background: a light switched on.
cv::Mat scaled(const cv::Mat& img, double gain) {
  cv::Mat out;
  img.convertTo(out, -1, gain);
  return out;
}

TEST(MotionDetector, AGlobalBrightnessStepMakesNoBlobs) {
  // Flicker and a light switched on change every pixel by up to 25 % at once: the gain is
  // estimated on the background and nothing is foreground.
  MotionDetector d(DetectorParams{});
  std::vector<vision::Blob> blobs;
  for (int k = 0; k < 10; ++k) d.detect(scene(-1), blobs);
  for (const double g : {1.25, 0.8, 1.1, 0.95}) {
    ASSERT_TRUE(d.detect(scaled(scene(-1), g), blobs));
    EXPECT_TRUE(blobs.empty()) << "gain " << g;
    EXPECT_NEAR(d.gain(), g, 0.02);
  }
  // ... and a target walking in under the new light is still seen whole.
  for (int k = 0; k < 3; ++k) d.detect(scaled(scene(100 + 4 * k), 1.25), blobs);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].bounding_box.height, 60, 6);
}

TEST(MotionDetector, AStillTargetStaysForegroundWhileKeptAndIsAbsorbedOtherwise) {
  DetectorParams p;
  p.background_absorb_frames = 10;
  p.ghost_edge_ratio = 0.0;  // this test is about the absorption alone
  for (const bool keep : {true, false}) {
    MotionDetector d(p);
    std::vector<vision::Blob> blobs;
    for (int k = 0; k < 5; ++k) d.detect(scene(-1), blobs);
    for (int k = 0; k < 5; ++k) d.detect(scene(100 + 4 * k), blobs);  // walks in, stops at x = 116
    const std::vector<cv::Rect2d> boxes{cv::Rect2d(110, 190, 40, 80)};
    for (int k = 0; k < 30; ++k) d.detect(scene(116), blobs, keep ? std::span<const cv::Rect2d>(boxes) : std::span<const cv::Rect2d>());
    if (keep) {
      ASSERT_EQ(blobs.size(), 1u) << "a tracked person who stops is kept";
      EXPECT_EQ(blobs[0].moving_px, 0);
      EXPECT_NEAR(blobs[0].bounding_box.height, 60, 6);
    } else {
      EXPECT_TRUE(blobs.empty()) << "a thing put down becomes background";
    }
  }
}

TEST(MotionDetector, AGhostIsAbsorbedAtOnceAndAStandingTargetIsNot) {
  // Present in the first frame (the first background) at x = 100, then gone: the place
  // where it stood differs from the background but has no outline in the frame: a ghost.
  DetectorParams p;
  p.background_absorb_frames = 200;  // not the absorption: the edge test alone
  MotionDetector d(p);
  std::vector<vision::Blob> blobs;
  d.detect(scene(100), blobs);
  for (int k = 0; k < 3; ++k) d.detect(scene(-1), blobs);
  EXPECT_TRUE(blobs.empty());
  EXPECT_GE(d.ghosts(), 1u);
  // A target that walks in and stands has its outline in the frame: kept as foreground.
  for (int k = 0; k < 5; ++k) d.detect(scene(300 + 4 * k), blobs);
  for (int k = 0; k < 10; ++k) d.detect(scene(316), blobs);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].bounding_box.x, 316, 4);
}

TEST(MotionDetector, PartsOfOneBodyStackedInAColumnAreOneBlob) {
  // A head, and below a collar that matches the background the rest of the body: two
  // components 10 px apart, one object (the gap is within group_gap_frac of the taller).
  const auto person = [](bool present) {
    cv::Mat img(240, 320, CV_8UC1, cv::Scalar(80));
    if (present) {
      cv::rectangle(img, cv::Rect(150, 60, 14, 16), cv::Scalar(200), cv::FILLED);   // head
      cv::rectangle(img, cv::Rect(146, 86, 22, 64), cv::Scalar(200), cv::FILLED);   // coat and legs
      cv::rectangle(img, cv::Rect(40, 100, 20, 50), cv::Scalar(200), cv::FILLED);   // someone else, apart
    }
    return img;
  };
  DetectorParams p;
  p.downscale = 1;
  MotionDetector d(p);
  std::vector<vision::Blob> blobs;
  d.detect(person(false), blobs);
  d.detect(person(true), blobs);
  ASSERT_EQ(blobs.size(), 2u);
  const auto& body = blobs[0].bounding_box.x > 100 ? blobs[0] : blobs[1];
  EXPECT_NEAR(body.bounding_box.y, 60, 3);
  EXPECT_NEAR(body.bounding_box.y + body.bounding_box.height, 150, 3);
  EXPECT_NEAR(body.bottom_px.y, 149, 2);  // the foot point is the legs'
  p.group_gap_frac = 0.0;
  MotionDetector apart(p);
  apart.detect(person(false), blobs);
  apart.detect(person(true), blobs);
  EXPECT_EQ(blobs.size(), 3u) << "without grouping: head, legs, the other one";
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
