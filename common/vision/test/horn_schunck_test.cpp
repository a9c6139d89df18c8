// Horn-Schunck (seed 002 §3.1): the fast sweep against a plain reference, known motions of
// analytic textures and of real images, degenerate input.

#include "common/vision/horn_schunck.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <vector>

#include "common/core/error.hpp"
#include "vision_test_util.hpp"

namespace argus::vision {
namespace {

using test::epe;

// Straightforward eqs. (22)-(23), one full sweep after another, with the same replicated
// border and the same convergence rule (check every `check_every` sweeps) as hs_iterate().
HsReport reference_iterate(const HsDerivatives& d, cv::Mat& u, cv::Mat& v, const HornSchunckParams& p) {
  const int h = u.rows, w = u.cols;
  auto at = [&](const cv::Mat& m, int i, int j) {
    return m.at<float>(std::clamp(i, 0, h - 1), std::clamp(j, 0, w - 1));
  };
  HsReport r;
  for (int n = 1; n <= p.iterations; ++n) {
    cv::Mat un(u.size(), CV_32F), vn(v.size(), CV_32F);
    float change = 0.0f;
    for (int i = 0; i < h; ++i) {
      for (int j = 0; j < w; ++j) {
        float mu, mv;
        if (p.average == LaplacianAverage::kHornSchunck) {
          mu = (at(u, i - 1, j) + at(u, i + 1, j) + at(u, i, j - 1) + at(u, i, j + 1)) / 6.0f +
               (at(u, i - 1, j - 1) + at(u, i - 1, j + 1) + at(u, i + 1, j - 1) + at(u, i + 1, j + 1)) / 12.0f;
          mv = (at(v, i - 1, j) + at(v, i + 1, j) + at(v, i, j - 1) + at(v, i, j + 1)) / 6.0f +
               (at(v, i - 1, j - 1) + at(v, i - 1, j + 1) + at(v, i + 1, j - 1) + at(v, i + 1, j + 1)) / 12.0f;
        } else {
          mu = (at(u, i - 1, j) + at(u, i + 1, j) + at(u, i, j - 1) + at(u, i, j + 1)) / 4.0f;
          mv = (at(v, i - 1, j) + at(v, i + 1, j) + at(v, i, j - 1) + at(v, i, j + 1)) / 4.0f;
        }
        const float ix = d.ix.at<float>(i, j), iy = d.iy.at<float>(i, j), it = d.it.at<float>(i, j);
        const float t = (ix * mu + iy * mv + it) / (p.alpha * p.alpha + ix * ix + iy * iy);
        un.at<float>(i, j) = mu - ix * t;  // eq. (22)
        vn.at<float>(i, j) = mv - iy * t;  // eq. (23)
        change = std::max({change, std::fabs(un.at<float>(i, j) - u.at<float>(i, j)),
                           std::fabs(vn.at<float>(i, j) - v.at<float>(i, j))});
      }
    }
    u = un;
    v = vn;
    r.iterations = n;
    if (p.tolerance > 0.0f && n % p.check_every == 0) {
      r.last_change_px = change;
      if (change < p.tolerance) {
        r.converged = true;
        break;
      }
    }
  }
  return r;
}

// Eqs. (15)-(17) written out for one cube, against hs_derivatives().
TEST(HornSchunckDerivatives, AreTheCubeStencilsOfTheSeed) {
  cv::Mat a = (cv::Mat_<float>(2, 2) << 1, 4, 2, 8);
  cv::Mat b = (cv::Mat_<float>(2, 2) << 3, 5, 7, 11);
  const HsDerivatives d = hs_derivatives(a, b);
  EXPECT_FLOAT_EQ(d.ix.at<float>(0, 0), 0.25f * ((4 - 1) + (8 - 2) + (5 - 3) + (11 - 7)));
  EXPECT_FLOAT_EQ(d.iy.at<float>(0, 0), 0.25f * ((2 - 1) + (8 - 4) + (7 - 3) + (11 - 5)));
  EXPECT_FLOAT_EQ(d.it.at<float>(0, 0), 0.25f * ((3 - 1) + (7 - 2) + (5 - 4) + (11 - 8)));
  // Last column: column j+1 is the column itself, so no x difference.
  EXPECT_FLOAT_EQ(d.ix.at<float>(0, 1), 0.0f);
  EXPECT_FLOAT_EQ(d.it.at<float>(1, 1), 0.25f * 4 * (11 - 8));
}

class HornSchunckFastSweep : public ::testing::TestWithParam<std::tuple<LaplacianAverage, int, cv::Size>> {};

TEST_P(HornSchunckFastSweep, MatchesTheReferenceIteration) {
  const auto [average, iterations, size] = GetParam();
  const test::Pair pr = test::synthetic_affine(size, test::similarity(size, 1.5, 1.02, 0.4, -0.3));
  const HsDerivatives d = hs_derivatives(pr.a, test::add_noise(pr.b, 2.0, 7));
  HornSchunckParams p;
  p.alpha = 8.0f;
  p.iterations = iterations;
  p.average = average;
  cv::Mat u = cv::Mat::zeros(size, CV_32F), v = cv::Mat::zeros(size, CV_32F);
  cv::Mat ur = u.clone(), vr = v.clone();
  const HsReport fast = hs_iterate(d, u, v, p);
  const HsReport ref = reference_iterate(d, ur, vr, p);
  EXPECT_EQ(fast.iterations, ref.iterations);
  EXPECT_LT(cv::norm(u, ur, cv::NORM_INF), 2e-5);
  EXPECT_LT(cv::norm(v, vr, cv::NORM_INF), 2e-5);
  EXPECT_GT(std::max(cv::norm(u, cv::NORM_INF), cv::norm(v, cv::NORM_INF)), 0.1);  // it did move
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, HornSchunckFastSweep,
    ::testing::Values(std::make_tuple(LaplacianAverage::kHornSchunck, 37, cv::Size(61, 47)),
                      std::make_tuple(LaplacianAverage::kFourNeighbour, 37, cv::Size(61, 47)),
                      std::make_tuple(LaplacianAverage::kHornSchunck, 1, cv::Size(33, 20)),
                      std::make_tuple(LaplacianAverage::kHornSchunck, 23, cv::Size(2, 2)),
                      std::make_tuple(LaplacianAverage::kFourNeighbour, 12, cv::Size(1, 9)),
                      std::make_tuple(LaplacianAverage::kHornSchunck, 25, cv::Size(40, 1))));

TEST(HornSchunckFastSweep, StopsOnTheToleranceWhereTheReferenceStops) {
  const cv::Size size(64, 48);
  const test::Pair pr = test::synthetic_affine(size, test::similarity(size, 0.0, 1.0, 0.3, 0.2));
  const HsDerivatives d = hs_derivatives(pr.a, pr.b);
  HornSchunckParams p;
  p.iterations = 5000;
  p.tolerance = 1e-4f;
  p.check_every = 7;
  cv::Mat u = cv::Mat::zeros(size, CV_32F), v = cv::Mat::zeros(size, CV_32F);
  cv::Mat ur = u.clone(), vr = v.clone();
  const HsReport fast = hs_iterate(d, u, v, p);
  const HsReport ref = reference_iterate(d, ur, vr, p);
  EXPECT_TRUE(fast.converged);
  EXPECT_EQ(fast.iterations, ref.iterations);
  EXPECT_LT(fast.iterations, 5000);
  EXPECT_EQ(fast.iterations % 7, 0);
  EXPECT_LT(fast.last_change_px, 1e-4f);
  EXPECT_LT(cv::norm(u, ur, cv::NORM_INF), 1e-4);
}

// Every float of u and v equal (EXPECT_EQ, and the bit patterns too, which also tells -0 from
// +0); reports the first cell that differs.
void expect_same_floats(const cv::Mat& fast, const cv::Mat& ref, const char* what) {
  ASSERT_EQ(fast.size(), ref.size()) << what;
  for (int i = 0; i < fast.rows; ++i) {
    for (int j = 0; j < fast.cols; ++j) {
      EXPECT_EQ(fast.at<float>(i, j), ref.at<float>(i, j)) << what << " at row " << i << ", column " << j;
      if (fast.at<float>(i, j) != ref.at<float>(i, j)) return;
    }
  }
  EXPECT_EQ(std::memcmp(fast.ptr(), ref.ptr(), fast.total() * sizeof(float)), 0) << what << ": bit patterns";
}

struct ExactCase {
  cv::Size size;
  LaplacianAverage average;
  int iterations;
  float tolerance;  // 0: no convergence check
  int check_every;
};

void PrintTo(const ExactCase& c, std::ostream* os) {
  *os << c.size.width << "x" << c.size.height
      << (c.average == LaplacianAverage::kHornSchunck ? " Horn-Schunck mean, " : " 4-neighbour mean, ")
      << c.iterations << " iterations, tolerance " << c.tolerance << " every " << c.check_every;
}

class HornSchunckExactSweep : public ::testing::TestWithParam<ExactCase> {};

// The banded, SIMD hs_iterate() against hs_iterate_reference() (the first implementation's row
// kernel, whole sweeps one after another): bit for bit, from a non-zero start, on sizes with
// odd widths and heights, rows narrower than a vector, and iteration counts that are not
// multiples of the band depth or of the rows per band step.
TEST_P(HornSchunckExactSweep, IsBitIdenticalToTheReferenceIteration) {
  const ExactCase c = GetParam();
  const test::Pair pr = test::synthetic_affine(c.size, test::similarity(c.size, 1.5, 1.02, 0.4, -0.3));
  const HsDerivatives d = hs_derivatives(pr.a, test::add_noise(pr.b, 2.0, 11));
  HornSchunckParams p;
  p.alpha = 7.0f;
  p.iterations = c.iterations;
  p.average = c.average;
  p.tolerance = c.tolerance;
  p.check_every = c.check_every;
  cv::Mat u(c.size, CV_32F), v(c.size, CV_32F);
  cv::randn(u, 0.0, 0.5);
  cv::randn(v, 0.0, 0.5);
  cv::Mat ur = u.clone(), vr = v.clone();
  const HsReport fast = hs_iterate(d, u, v, p);
  const HsReport ref = hs_iterate_reference(d, ur, vr, p);
  EXPECT_EQ(fast.iterations, ref.iterations);
  EXPECT_EQ(fast.converged, ref.converged);
  EXPECT_EQ(fast.last_change_px, ref.last_change_px);
  expect_same_floats(u, ur, "u");
  expect_same_floats(v, vr, "v");
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, HornSchunckExactSweep,
    ::testing::Values(ExactCase{{1, 1}, LaplacianAverage::kHornSchunck, 3, 0.0f, 10},
                      ExactCase{{2, 2}, LaplacianAverage::kHornSchunck, 23, 0.0f, 10},
                      ExactCase{{1, 9}, LaplacianAverage::kFourNeighbour, 12, 0.0f, 10},
                      ExactCase{{40, 1}, LaplacianAverage::kHornSchunck, 25, 0.0f, 10},
                      ExactCase{{9, 7}, LaplacianAverage::kHornSchunck, 17, 0.0f, 10},
                      ExactCase{{17, 13}, LaplacianAverage::kHornSchunck, 37, 0.0f, 10},
                      ExactCase{{33, 20}, LaplacianAverage::kFourNeighbour, 1, 0.0f, 10},
                      ExactCase{{61, 47}, LaplacianAverage::kHornSchunck, 101, 0.0f, 10},
                      ExactCase{{61, 47}, LaplacianAverage::kFourNeighbour, 29, 0.0f, 10},
                      ExactCase{{64, 48}, LaplacianAverage::kHornSchunck, 5000, 1e-4f, 7},
                      ExactCase{{97, 31}, LaplacianAverage::kHornSchunck, 55, 0.0f, 10},
                      ExactCase{{321, 17}, LaplacianAverage::kHornSchunck, 19, 0.0f, 10},
                      ExactCase{{320, 240}, LaplacianAverage::kHornSchunck, 100, 0.0f, 10},
                      ExactCase{{319, 241}, LaplacianAverage::kFourNeighbour, 33, 1e-3f, 3}));

// One workspace through frames of different sizes, as a caller that changes resolution keeps
// it: what a larger frame left in the buffers must not reach a smaller one's result.
TEST(HornSchunckExactSweep, AWorkspaceReusedAcrossSizesChangesNothing) {
  HsWorkspace ws;
  for (const cv::Size size : {cv::Size(130, 70), cv::Size(35, 21), cv::Size(130, 70), cv::Size(16, 40)}) {
    const test::Pair pr = test::synthetic_affine(size, test::similarity(size, 0.5, 1.0, 0.3, 0.2));
    const HsDerivatives d = hs_derivatives(pr.a, pr.b);
    HornSchunckParams p;
    p.iterations = 41;
    cv::Mat u = cv::Mat::zeros(size, CV_32F), v = cv::Mat::zeros(size, CV_32F);
    cv::Mat ur = u.clone(), vr = v.clone();
    (void)hs_iterate(d, u, v, p, ws);
    (void)hs_iterate_reference(d, ur, vr, p);
    expect_same_floats(u, ur, "u");
    expect_same_floats(v, vr, "v");
  }
}

// horn_schunck() (per-thread scratch) against its steps written out with the reference
// iteration: 8-bit and float frames, pre-smoothed or not, sizes changing between calls.
TEST(HornSchunckExactSweep, TheWholeCallIsItsStepsWithTheReferenceIteration) {
  for (const cv::Size size : {cv::Size(96, 64), cv::Size(45, 33), cv::Size(96, 64)}) {
    const test::Pair pr = test::synthetic_affine(size, test::similarity(size, 0.8, 1.01, 0.5, -0.2));
    for (const bool bytes : {true, false}) {
      for (const float sigma : {0.0f, 0.8f}) {
        cv::Mat a = pr.a, b = pr.b;
        if (bytes) {
          pr.a.convertTo(a, CV_8U);
          pr.b.convertTo(b, CV_8U);
        }
        HornSchunckParams p;
        p.alpha = 6.0f;
        p.iterations = 45;
        p.presmooth_sigma = sigma;
        const cv::Mat flow = horn_schunck(a, b, p);
        cv::Mat fa, fb;
        a.convertTo(fa, CV_32F);
        b.convertTo(fb, CV_32F);
        if (sigma > 0.0f) {
          cv::GaussianBlur(fa, fa, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
          cv::GaussianBlur(fb, fb, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
        }
        const HsDerivatives d = hs_derivatives(fa, fb);
        cv::Mat u = cv::Mat::zeros(size, CV_32F), v = cv::Mat::zeros(size, CV_32F);
        (void)hs_iterate_reference(d, u, v, p);
        const cv::Mat want = cells_to_pixels(u, v);
        ASSERT_EQ(flow.size(), want.size());
        EXPECT_EQ(std::memcmp(flow.ptr(), want.ptr(), flow.total() * flow.elemSize()), 0)
            << size << (bytes ? " 8-bit" : " float") << " frames, sigma " << sigma;
      }
    }
  }
}

TEST(HornSchunck, RecoversASubpixelTranslation) {
  const cv::Size size(96, 80);
  const test::Pair pr = test::synthetic_affine(size, test::similarity(size, 0.0, 1.0, 0.4, -0.3));
  HornSchunckParams p;
  p.alpha = 5.0f;
  p.iterations = 300;
  const double e = epe(horn_schunck(pr.a, pr.b, p), pr.truth, 8);
  std::cout << "[ figure   ] EPE " << e << " px\n";
  EXPECT_LT(e, 0.02);
}

TEST(HornSchunck, RecoversASmallRotationAndZoom) {
  const cv::Size size(128, 96);
  for (const auto& [deg, scale] : {std::pair{0.6, 1.0}, std::pair{0.0, 1.012}}) {
    const test::Pair pr = test::synthetic_affine(size, test::similarity(size, deg, scale, 0.0, 0.0));
    HornSchunckParams p;
    p.alpha = 5.0f;
    p.iterations = 400;
    const double e = epe(horn_schunck(pr.a, pr.b, p), pr.truth, 8);
    std::cout << "[ figure   ] rotation " << deg << " deg, zoom " << scale << ": EPE " << e << " px\n";
    EXPECT_LT(e, 0.03) << "rotation " << deg << " deg, zoom " << scale;
  }
}

TEST(HornSchunck, StaysAccurateUnderNoise) {
  const cv::Size size(96, 80);
  const test::Pair pr = test::synthetic_affine(size, test::similarity(size, 0.0, 1.0, 0.5, 0.25));
  HornSchunckParams p;
  p.alpha = 15.0f;
  p.iterations = 400;
  p.presmooth_sigma = 1.0f;
  const cv::Mat flow = horn_schunck(test::add_noise(pr.a, 3.0, 1), test::add_noise(pr.b, 3.0, 2), p);
  const double e = epe(flow, pr.truth, 8);
  std::cout << "[ figure   ] EPE " << e << " px\n";
  EXPECT_LT(e, 0.12);
}

TEST(HornSchunck, RecoversSubpixelMotionOfRealTexture) {
  const cv::Mat whale = test::resized(test::rubberwhale(), {320, 240});
  ASSERT_FALSE(whale.empty());
  const test::Pair pr = test::real_affine(whale, test::similarity(whale.size(), 0.3, 1.005, 0.35, -0.25));
  HornSchunckParams p;
  p.alpha = 6.0f;
  p.iterations = 200;
  p.presmooth_sigma = 1.0f;
  const double e = epe(horn_schunck(pr.a, pr.b, p), pr.truth, 16);
  std::cout << "[ figure   ] EPE " << e << " px\n";
  EXPECT_LT(e, 0.15);
}

TEST(HornSchunck, FlatImageGivesAZeroField) {
  const cv::Mat flat(40, 50, CV_8U, cv::Scalar(77));
  const cv::Mat flow = horn_schunck(flat, flat, {});
  ASSERT_EQ(flow.type(), CV_32FC2);
  EXPECT_EQ(cv::norm(flow, cv::NORM_INF), 0.0);
}

TEST(HornSchunck, RejectsDegenerateInputWithAUsageError) {
  const cv::Mat a(20, 30, CV_32F, cv::Scalar(1.0f));
  cv::Mat nan = a.clone();
  nan.at<float>(3, 4) = std::numeric_limits<float>::quiet_NaN();
  auto expect_usage = [](auto&& f, const char* what) {
    try {
      f();
      ADD_FAILURE() << what << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kUsage) << what;
    }
  };
  expect_usage([&] { (void)horn_schunck(cv::Mat(), a, {}); }, "empty");
  expect_usage([&] { (void)horn_schunck(a, cv::Mat(21, 30, CV_32F, cv::Scalar(0)), {}); }, "size");
  expect_usage([&] { (void)horn_schunck(a, nan, {}); }, "NaN");
  HornSchunckParams bad;
  bad.alpha = 0.0f;
  expect_usage([&] { (void)horn_schunck(a, a, bad); }, "alpha");
  HsPyramidParams badp;
  badp.warps = 0;
  expect_usage([&] { (void)horn_schunck_pyramid(a, a, badp); }, "warps");
}

TEST(HornSchunckPyramid, RecoversMotionsOfSeveralPixelsOnRealImages) {
  const cv::Mat whale = test::resized(test::rubberwhale(), {320, 240});
  const cv::Mat street = test::resized(test::vtest_frame(10), {320, 240});
  ASSERT_FALSE(whale.empty());
  ASSERT_FALSE(street.empty());
  HsPyramidParams p;
  p.level.alpha = 6.0f;
  p.level.iterations = 40;
  p.level.presmooth_sigma = 0.8f;
  struct Case {
    const cv::Mat* img;
    double deg, scale, tx, ty, bound;
  };
  for (const Case& c : {Case{&whale, 0.0, 1.0, 3.6, -2.3, 0.15}, Case{&whale, 3.0, 1.0, 1.0, 0.5, 0.15},
                        Case{&street, 0.0, 1.04, -1.5, 2.0, 0.15}}) {
    const test::Pair pr = test::real_affine(*c.img, test::similarity(c.img->size(), c.deg, c.scale, c.tx, c.ty));
    const cv::Mat flow = horn_schunck_pyramid(pr.a, pr.b, p);
    const double single = epe(horn_schunck(pr.a, pr.b, p.level), pr.truth, 16);
    const double e = epe(flow, pr.truth, 16);
    std::cout << "[ figure   ] " << c.deg << " deg, zoom " << c.scale << ", t (" << c.tx << ", " << c.ty
              << "): EPE pyramid " << e << " px, one level " << single << " px\n";
    EXPECT_LT(e, c.bound) << c.deg << " deg, zoom " << c.scale << ", t (" << c.tx << ", " << c.ty << ")";
    EXPECT_LT(e, 0.5 * single) << "the pyramid must beat one level on motions above a pixel";
  }
}

TEST(HornSchunckPyramid, FlatImageGivesAZeroField) {
  const cv::Mat flat(64, 64, CV_32F, cv::Scalar(10.0f));
  EXPECT_EQ(cv::norm(horn_schunck_pyramid(flat, flat, {}), cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace argus::vision
