// Lucas-Kanade pipeline (seed 000 §3): eigenvalue point selection, pyramidal tracking,
// forward-backward check.

#include "common/vision/lucas_kanade.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "common/core/error.hpp"
#include "vision_test_util.hpp"

namespace argus::vision {
namespace {

double truth_error(const TrackedPoint& t, const cv::Mat& truth) {
  const cv::Vec2f g = truth.at<cv::Vec2f>(cvRound(t.p.y), cvRound(t.p.x));
  const cv::Point2f f = t.flow();
  return std::hypot(static_cast<double>(f.x - g[0]), static_cast<double>(f.y - g[1]));
}

TEST(PointSelection, TakesCornersAndNeitherEdgesNorFlatAreas) {
  cv::Mat img(120, 120, CV_8U, cv::Scalar(30));
  cv::rectangle(img, cv::Rect(30, 40, 50, 40), cv::Scalar(220), cv::FILLED);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  PointSelectionParams p;
  p.min_distance_px = 5.0f;
  const auto pts = select_points(img, p);
  const std::vector<cv::Point2f> corners{{30, 40}, {79, 40}, {30, 79}, {79, 79}};
  ASSERT_GE(pts.size(), 4u);
  for (const cv::Point2f& c : corners) {
    double best = 1e9;
    for (const auto& q : pts) best = std::min(best, cv::norm(q - c));
    EXPECT_LT(best, 3.0) << "no point at corner " << c;
  }
  for (const auto& q : pts) {
    double best = 1e9;
    for (const auto& c : corners) best = std::min(best, cv::norm(q - c));
    EXPECT_LT(best, 5.0) << "point " << q << " is on an edge or in a flat area";
  }
}

TEST(PointSelection, RejectsEdgesByTheEigenvalueRatio) {
  // A straight edge: λ1 large, λ2 about zero; with no ratio bound it still must not pass.
  cv::Mat img(80, 80, CV_8U, cv::Scalar(20));
  img(cv::Rect(40, 0, 40, 80)).setTo(200);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  EXPECT_TRUE(select_points(img, {}).empty());
}

TEST(PointSelection, KeepsTheLimitsOnCountAndDistanceStrongestFirst) {
  const cv::Mat whale = test::rubberwhale();
  ASSERT_FALSE(whale.empty());
  PointSelectionParams p;
  p.max_points = 200;
  p.min_distance_px = 9.0f;
  const auto pts = select_points(whale, p);
  ASSERT_EQ(pts.size(), 200u);
  const cv::Mat ev = structure_eigenvalues(whale, p.window_px);
  float last = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const cv::Vec2f e = ev.at<cv::Vec2f>(cvRound(pts[i].y), cvRound(pts[i].x));
    EXPECT_LE(e[1], last);
    EXPECT_LE(e[0], p.max_eigenvalue_ratio * e[1]);
    last = e[1];
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE(cv::norm(pts[i] - pts[j]), 9.0 - 1e-6);
  }
}

TEST(PointSelection, FlatImageGivesNoPoints) {
  EXPECT_TRUE(select_points(cv::Mat(50, 50, CV_8U, cv::Scalar(100)), {}).empty());
}

struct Motion {
  double deg, scale, tx, ty;
  double median_bound_px;  // LK fits a translation per window: rotation and zoom cost accuracy
};

class LucasKanadeRealMotion : public ::testing::TestWithParam<Motion> {};

TEST_P(LucasKanadeRealMotion, TracksSelectedPointsToASubpixelAccuracy) {
  const Motion m = GetParam();
  for (const cv::Mat& img : {test::rubberwhale(), test::vtest_frame(20)}) {
    ASSERT_FALSE(img.empty());
    const test::Pair pr = test::real_affine(img, test::similarity(img.size(), m.deg, m.scale, m.tx, m.ty));
    const auto pts = select_points(pr.a, {});
    ASSERT_GE(pts.size(), 200u);
    const auto tracked = track_points(pr.a, pr.b, pts, {});
    ASSERT_EQ(tracked.size(), pts.size());
    int ok = 0;
    std::vector<double> errors;
    for (std::size_t i = 0; i < tracked.size(); ++i) {
      const TrackedPoint& t = tracked[i];
      EXPECT_EQ(t.p, pts[i]);
      if (t.status != TrackStatus::kOk) continue;
      EXPECT_LT(t.fb_error_px, 0.1f);
      // Points whose true target left frame B (or whose window reaches the reflected border
      // that warpAffine filled in) have no right answer.
      const cv::Vec2f g = pr.truth.at<cv::Vec2f>(cvRound(t.p.y), cvRound(t.p.x));
      const cv::Point2f target = t.p + cv::Point2f(g[0], g[1]);
      if (!cv::Rect2f(12.0f, 12.0f, static_cast<float>(img.cols - 24), static_cast<float>(img.rows - 24))
               .contains(target)) {
        continue;
      }
      const double e = truth_error(t, pr.truth);
      errors.push_back(e);
      ++ok;
    }
    ASSERT_GT(errors.size(), 100u);
    std::sort(errors.begin(), errors.end());
    const double median = errors[errors.size() / 2];
    const double p90 = errors[errors.size() * 9 / 10];
    const auto gross = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 1.0; });
    std::cout << "[ figure   ] " << ok << "/" << tracked.size() << " kept, error median " << median
              << " px, 90% " << p90 << " px, " << gross << " above 1 px\n";
    EXPECT_GT(ok, static_cast<int>(0.6 * static_cast<double>(tracked.size())));
    EXPECT_LT(median, m.median_bound_px);
    EXPECT_LT(p90, 0.3);
    // Consistent but wrong tracks on repetitive texture pass the forward-backward check too
    // (seed 000 §4 removes them by the motion model); they must stay rare.
    EXPECT_LT(static_cast<double>(gross), 0.04 * static_cast<double>(errors.size()));
  }
}

INSTANTIATE_TEST_SUITE_P(Affine, LucasKanadeRealMotion,
                         ::testing::Values(Motion{0.0, 1.0, 2.3, -1.7, 0.08}, Motion{2.0, 1.0, 0.0, 0.0, 0.12},
                                           Motion{0.0, 1.03, 1.0, 1.0, 0.12},
                                           Motion{-1.5, 0.98, -6.0, 3.0, 0.12}));

TEST(LucasKanade, ForwardBackwardCheckRejectsPointsOfAReplacedRegion) {
  const cv::Mat whale = test::rubberwhale();
  ASSERT_FALSE(whale.empty());
  const test::Pair pr = test::real_affine(whale, test::similarity(whale.size(), 0.0, 1.0, 1.5, 0.5));
  // In frame B a block shows other content (a flipped copy): an occlusion.
  cv::Mat b = pr.b.clone();
  const cv::Rect block(200, 100, 160, 160);
  cv::Mat flipped;
  cv::flip(pr.b(block), flipped, -1);
  flipped.copyTo(b(block));
  const auto pts = select_points(pr.a, {});
  const auto tracked = track_points(pr.a, b, pts, {});
  int inside = 0, inside_ok = 0, outside = 0, outside_ok = 0;
  const cv::Rect core(block.x + 15, block.y + 15, block.width - 30, block.height - 30);
  for (const TrackedPoint& t : tracked) {
    const bool in = core.contains(cv::Point(cvRound(t.p.x), cvRound(t.p.y)));
    const bool ok = t.status == TrackStatus::kOk;
    if (in) {
      ++inside;
      inside_ok += ok ? 1 : 0;
      if (ok) {
        EXPECT_LT(truth_error(t, pr.truth), 0.5) << "kept a wrong track at " << t.p;
      }
    } else if (!block.contains(cv::Point(cvRound(t.p.x), cvRound(t.p.y)))) {
      ++outside;
      outside_ok += ok ? 1 : 0;
    }
  }
  ASSERT_GT(inside, 10);
  std::cout << "[ figure   ] occluded block: " << inside_ok << "/" << inside << " kept; elsewhere "
            << outside_ok << "/" << outside << "\n";
  EXPECT_LT(inside_ok, inside / 5);
  EXPECT_GT(outside_ok, outside * 7 / 10);
}

TEST(LucasKanade, ForwardBackwardThresholdIsConfigurable) {
  const cv::Mat img = test::vtest_frame(30);
  ASSERT_FALSE(img.empty());
  const cv::Mat next = test::vtest_frame(31);  // real motion of people and noise
  const auto pts = select_points(img, {});
  LucasKanadeParams strict, loose;
  strict.fb_threshold_px = 0.02f;
  loose.fb_threshold_px = 5.0f;
  auto count = [](const std::vector<TrackedPoint>& v) {
    return std::count_if(v.begin(), v.end(), [](const TrackedPoint& t) { return t.status == TrackStatus::kOk; });
  };
  const auto s = track_points(img, next, pts, strict);
  const auto l = track_points(img, next, pts, loose);
  EXPECT_LT(count(s), count(l));
  for (const auto& t : s) {
    if (t.status == TrackStatus::kOk) {
      EXPECT_LT(t.fb_error_px, 0.02f);
    }
    if (t.status == TrackStatus::kForwardBackward) {
      EXPECT_GE(t.fb_error_px, 0.02f);
    }
  }
}

// One workspace through frames of different sizes and point sets, as a caller that tracks
// frame after frame keeps it: every result as from a fresh workspace.
TEST(LucasKanade, AWorkspaceReusedAcrossFramesChangesNothing) {
  const cv::Mat whale = test::rubberwhale();
  const cv::Mat street = test::vtest_frame(30);
  ASSERT_FALSE(whale.empty());
  ASSERT_FALSE(street.empty());
  const cv::Mat small_whale = test::resized(whale, {320, 240});
  LkWorkspace reused;
  struct Frames {
    const cv::Mat* a;
    const cv::Mat* b;
  };
  const cv::Mat street_next = test::vtest_frame(31);
  const test::Pair moved = test::real_affine(small_whale, test::similarity(small_whale.size(), 1.0, 1.0, 2.0, -1.0));
  // vtest at its 768x576, the whale at 320x240: the pyramids change size between the frames.
  for (const Frames f : {Frames{&street, &street_next}, Frames{&moved.a, &moved.b}, Frames{&street, &street_next}}) {
    PointSelectionParams sel;
    sel.max_points = 150;
    const auto pts = select_points(*f.a, sel);
    ASSERT_FALSE(pts.empty());
    LkWorkspace fresh;
    const auto want = track_points(*f.a, *f.b, pts, {}, fresh);
    for (const auto& got : {track_points(*f.a, *f.b, pts, {}, reused), track_points(*f.a, *f.b, pts, {})}) {
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ(got[i].q, want[i].q) << "point " << i;
        EXPECT_EQ(got[i].status, want[i].status) << "point " << i;
        if (want[i].status != TrackStatus::kLost) {
          EXPECT_EQ(got[i].fb_error_px, want[i].fb_error_px) << "point " << i;
        }
      }
    }
  }
}

TEST(LucasKanade, FlatImagesLoseEveryPointAndEmptyInputGivesNothing) {
  const cv::Mat flat(60, 60, CV_8U, cv::Scalar(50));
  const auto t = track_points(flat, flat, {{30.0f, 30.0f}, {10.5f, 20.0f}}, {});
  ASSERT_EQ(t.size(), 2u);
  for (const auto& p : t) {
    EXPECT_EQ(p.status, TrackStatus::kLost);
    EXPECT_EQ(p.q, p.p);
  }
  EXPECT_TRUE(track_points(flat, flat, {}, {}).empty());
}

TEST(LucasKanade, RejectsBadInputWithAUsageError) {
  const cv::Mat a(40, 40, CV_8U, cv::Scalar(1));
  auto expect_usage = [](auto&& f, const char* what) {
    try {
      f();
      ADD_FAILURE() << what << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kUsage) << what;
    }
  };
  expect_usage([&] { (void)track_points(cv::Mat(), a, {}, {}); }, "empty");
  expect_usage([&] { (void)track_points(a, cv::Mat(41, 40, CV_8U), {}, {}); }, "size");
  expect_usage([&] { (void)track_points(a, a, {{std::nanf(""), 1.0f}}, {}); }, "NaN point");
  LucasKanadeParams even;
  even.window_px = 20;
  expect_usage([&] { (void)track_points(a, a, {}, even); }, "even window");
  expect_usage([&] { (void)select_points(cv::Mat(), {}); }, "empty selection");
}

}  // namespace
}  // namespace argus::vision
