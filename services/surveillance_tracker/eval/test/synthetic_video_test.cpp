// The generated clips: GIVEN a recipe and a seed WHEN rendered THEN the truth is where the
// pixels changed, visibility is right, and the same seed gives the same bytes.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <set>

#include "services/surveillance_tracker/eval/synthetic_video.hpp"

namespace argus::surveillance::eval {
namespace {

SceneRecipe flat_recipe() {
  SceneRecipe r;
  r.name = "flat";
  r.background_bgr = cv::Mat(288, 384, CV_8UC3, cv::Scalar(128, 128, 128));
  r.disturbances = {};  // no noise, no flicker: changed pixels are people only
  return r;
}

TEST(SyntheticVideo, ProjectionAndBackProjectionAgree) {
  CameraRig rig;
  Eigen::Vector2d g;
  ASSERT_TRUE(ground_at_pixel(rig, {100.0, 250.0}, g));
  const Eigen::Vector2d px = project(rig, {g.x(), g.y(), 0.0});
  EXPECT_NEAR(px.x(), 100.0, 1e-9);
  EXPECT_NEAR(px.y(), 250.0, 1e-9);
  // 200 px above the image: 46° above the optical axis of a camera pitched down 30°, so 16°
  // above the horizon; the top row itself still looks 6.5° down at the ground.
  EXPECT_FALSE(ground_at_pixel(rig, {192.0, -200.0}, g));
  EXPECT_TRUE(ground_at_pixel(rig, {192.0, 0.0}, g));
}

TEST(SyntheticVideo, APersonWalksPausesAndLeaves) {
  Person p;
  p.speed_mps = 1.0;
  p.start_s = 1.0;
  p.path = {{{0.0, 10.0}}, {{2.0, 10.0}, 3.0}, {{2.0, 12.0}}};
  Eigen::Vector2d g;
  double walked = 0.0;
  bool paused = false;
  EXPECT_FALSE(person_at(p, 0.5, g, walked, paused));  // not yet
  ASSERT_TRUE(person_at(p, 2.0, g, walked, paused));
  EXPECT_NEAR(g.x(), 1.0, 1e-12);
  EXPECT_FALSE(paused);
  ASSERT_TRUE(person_at(p, 4.5, g, walked, paused));  // arrived at 3.0, stands until 6.0
  EXPECT_TRUE(paused);
  EXPECT_NEAR(walked, 2.0, 1e-12);
  ASSERT_TRUE(person_at(p, 7.0, g, walked, paused));
  EXPECT_NEAR(g.y(), 11.0, 1e-12);
  EXPECT_FALSE(person_at(p, 8.5, g, walked, paused));  // gone after the last waypoint
}

TEST(SyntheticVideo, TruthBoxesHoldEveryChangedPixelAndTheSameSeedGivesTheSameBytes) {
  const Scene scene = make_scene(flat_recipe(), 7);
  ASSERT_GE(scene.people.size(), 6u);
  int frames_with_people = 0;
  std::set<uint64_t> seen;
  for (int k = 0; k < scene.frames; k += 10) {
    const Frame f = render(scene, k);
    cv::Mat diff, grey;
    cv::absdiff(f.bgr, scene.background_bgr, diff);
    cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
    cv::Mat outside = grey > 12;
    for (const auto& t : f.truth) {
      seen.insert(t.id);
      EXPECT_GE(t.visible, 0.0);
      EXPECT_LE(t.visible, 1.0);
      // Grown by 2 px: the optical blur spreads a person's edge by about a pixel.
      const cv::Rect grown = cv::Rect(t.box_px) + cv::Size(4, 4) - cv::Point(2, 2);
      outside(grown & cv::Rect(0, 0, 384, 288)) = 0;
    }
    EXPECT_EQ(cv::countNonZero(outside), 0) << "frame " << k << ": changed pixels outside every truth box";
    if (!f.truth.empty()) ++frames_with_people;
    const Frame again = render(scene, k);
    EXPECT_EQ(cv::norm(f.bgr, again.bgr, cv::NORM_INF), 0.0);
  }
  EXPECT_GE(frames_with_people, 20);
  EXPECT_GE(seen.size(), 6u);  // the crossing and meeting pairs, the pauser, the others
}

TEST(SyntheticVideo, ANearerPersonHidesAFartherOne) {
  Scene scene = make_scene(flat_recipe(), 1);
  scene.people.clear();
  Person far, near;
  far.id = 1;
  near.id = 2;
  Eigen::Vector2d g;
  ASSERT_TRUE(ground_at_pixel(scene.camera, {192.0, 200.0}, g));
  far.path = {{g + Eigen::Vector2d(0.0, 0.4), 10.0}};
  near.path = {{g, 10.0}};
  scene.people = {far, near};
  const Frame f = render(scene, 0);
  ASSERT_EQ(f.truth.size(), 2u);
  EXPECT_LT(f.truth[0].visible, 0.6);  // mostly behind the near one
  EXPECT_DOUBLE_EQ(f.truth[1].visible, 1.0);
  EXPECT_TRUE(f.truth[1].paused);
}

TEST(SyntheticVideo, DisturbancesChangeTheImageDeterministically) {
  SceneRecipe r = flat_recipe();
  r.disturbances = {.noise_sigma = 3.0, .flicker = 0.05, .brightness_step = 0.2, .jpeg_quality = 60, .shadow_strength = 0.3};
  const Scene scene = make_scene(r, 3);
  const Frame a = render(scene, 55), b = render(scene, 55), c = render(scene, 56);
  EXPECT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.bgr, c.bgr, cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace argus::surveillance::eval
