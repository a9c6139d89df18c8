#include <gtest/gtest.h>

#include "services/camera_source/core/moving_texture.hpp"

namespace argus::camera {
namespace {

MovingTextureParams translation(double vx, double vy) {
  MovingTextureParams p;
  p.width_px = 160;
  p.height_px = 120;
  p.vx_px_per_frame = vx;
  p.vy_px_per_frame = vy;
  return p;
}

TEST(MovingTexture, SameParamsGiveIdenticalFrames) {
  const MovingTexture a(translation(1.5, -0.5));
  const MovingTexture b(translation(1.5, -0.5));
  cv::Mat fa, fb;
  for (int64_t k : {0, 1, 17}) {
    a.render(k, fa);
    b.render(k, fb);
    EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0) << "frame " << k;
  }
}

TEST(MovingTexture, DifferentSeedsGiveDifferentScenes) {
  auto p = translation(1, 0);
  const MovingTexture a(p);
  p.seed = 2;
  const MovingTexture b(p);
  cv::Mat fa, fb;
  a.render(0, fa);
  b.render(0, fb);
  EXPECT_GT(cv::norm(fa, fb, cv::NORM_L1) / static_cast<double>(fa.total()), 10.0);
}

TEST(MovingTexture, IntegerTranslationShiftsThePixelsExactly) {
  // Known motion: frame k+1 is frame k moved by (vx, vy) = (3, 2) px.
  const MovingTexture scene(translation(3, 2));
  cv::Mat f0, f1;
  scene.render(4, f0);
  scene.render(5, f1);
  const cv::Rect inner(0, 0, f0.cols - 3, f0.rows - 2);
  const cv::Mat moved = f1(inner + cv::Point(3, 2));
  EXPECT_EQ(cv::norm(f0(inner), moved, cv::NORM_INF), 0.0);
}

TEST(MovingTexture, TextureHasDetailForOpticalFlow) {
  const MovingTexture scene(translation(0, 0));
  cv::Mat f;
  scene.render(0, f);
  cv::Scalar mean, stddev;
  cv::meanStdDev(f, mean, stddev);
  EXPECT_GT(stddev[0], 25.0);  // contrast
  // Neighbouring pixels differ: fine-scale texture, not flat colour.
  cv::Mat grey;
  cv::extractChannel(f, grey, 0);
  cv::Mat dx;
  cv::absdiff(grey.colRange(1, grey.cols), grey.colRange(0, grey.cols - 1), dx);
  EXPECT_GT(cv::mean(dx)[0], 1.0);
}

TEST(MovingTexture, TextureTilesSeamlessly) {
  const cv::Mat t = make_pink_noise_texture(256, 1, 7, 1.1);
  cv::Mat ti;
  t.convertTo(ti, CV_32F);
  // The jump across the wrap-around edge is like any other column step.
  const double wrap = cv::norm(ti.col(0), ti.col(ti.cols - 1), cv::NORM_L1);
  const double inner = cv::norm(ti.col(100), ti.col(101), cv::NORM_L1);
  EXPECT_LT(wrap, 3.0 * inner);
}

TEST(MovingTexture, MotionModelIsASimilarityAboutTheCentre) {
  MovingTextureParams p = translation(1, 2);
  p.rotation_rad_per_frame = 0.01;
  p.scale_per_frame = 1.02;
  const cv::Matx23d A = moving_texture_motion(p, 3);
  // The image centre moves by the translation only.
  const cv::Vec3d c((p.width_px - 1) * 0.5, (p.height_px - 1) * 0.5, 1.0);
  const cv::Vec2d moved = A * c;
  EXPECT_NEAR(moved[0] - c[0], 3.0, 1e-9);
  EXPECT_NEAR(moved[1] - c[1], 6.0, 1e-9);
  // Scale s^k and rotation k*theta.
  EXPECT_NEAR(std::hypot(A(0, 0), A(1, 0)), std::pow(1.02, 3), 1e-12);
  EXPECT_NEAR(std::atan2(A(1, 0), A(0, 0)), 0.03, 1e-12);
  // Frame 0 is the identity.
  const cv::Matx23d I = moving_texture_motion(p, 0);
  EXPECT_NEAR(I(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(I(0, 2), 0.0, 1e-12);
}

TEST(MovingTexture, NoiseIsSeededPerFrame) {
  auto p = translation(0, 0);
  p.noise_stddev = 8;
  const MovingTexture scene(p);
  cv::Mat a, b, c;
  scene.render(2, a);
  scene.render(2, b);
  scene.render(3, c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);  // deterministic
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);  // but not the same noise every frame
}

TEST(MovingTexture, GreyScene) {
  auto p = translation(1, 1);
  p.colour = false;
  cv::Mat f;
  MovingTexture(p).render(0, f);
  EXPECT_EQ(f.type(), CV_8UC1);
  EXPECT_EQ(f.size(), cv::Size(160, 120));
}

}  // namespace
}  // namespace argus::camera
