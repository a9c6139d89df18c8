// The head's eyes as cameras: the zoom sets the focal length, the aperture the exposure (after
// the lens' blur), the focus what is sharp; the config mapping; refused lens settings.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "common/world/world.hpp"
#include "services/camera_source/core/eye_optics.hpp"

namespace argus::camera {
namespace {

double laplacian_energy(const cv::Mat& bgr) {
  cv::Mat grey, lap;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, lap, CV_32F);
  return cv::mean(lap.mul(lap))[0];
}

struct Plaza {
  world::World world{[] {
    config::WorldConfig c;
    c.set_scene(config::WorldConfig::PLAZA);
    return c;
  }()};
  world::Renderer renderer{world, world::RenderParams{}};
  // The head's place in deploy/surveillance, looking north along the plaza.
  Eigen::Isometry3d T = world::camera_pose({0.0, -12.0, 1.5}, M_PI / 2, 0.12, 0.0);
};

TEST(EyeOptics, ZoomSetsTheFocalLengthAndTheLensItsThinLens) {
  EyeOptics o;
  const world::PinholeCamera k = eye_camera(o, 25.0);
  EXPECT_DOUBLE_EQ(k.fx_px, 25.0 * 320 / 8.8);
  EXPECT_DOUBLE_EQ(k.cx_px, 159.5);
  const world::ThinLens l = eye_thin_lens(o, {.zoom_mm = 50.0, .focus_dioptre = 0.2, .aperture_f_number = 2.8});
  EXPECT_DOUBLE_EQ(l.focal_length_mm, 50.0);
  EXPECT_DOUBLE_EQ(l.f_number, 2.8);
  EXPECT_DOUBLE_EQ(l.pixel_pitch_mm, 8.8 / 320);
  o.reference_f_number = 4.0;
  o.brightness_change_s = 2.0;
  o.brightness_after = 0.5;
  EXPECT_DOUBLE_EQ(eye_exposure_gain(o, 2.0, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(eye_exposure_gain(o, 2.0, 2.5), 2.0);
}

TEST(EyeOptics, ConfigMapping) {
  config::CameraSourceConfig cfg;
  cfg.mutable_world_camera()->set_width_px(640);
  cfg.mutable_world_camera()->set_height_px(480);
  cfg.mutable_stereo_head()->set_sensor_width_mm(6.4);
  EXPECT_FALSE(eye_optics(cfg).defocus.has_value());  // the default: pinhole frames
  cfg.mutable_stereo_head()->set_defocus(true);
  cfg.mutable_stereo_head()->set_max_blur_px(12.0);
  const EyeOptics o = eye_optics(cfg);
  EXPECT_EQ(o.width_px, 640);
  EXPECT_DOUBLE_EQ(o.sensor_width_mm, 6.4);
  ASSERT_TRUE(o.defocus.has_value());
  EXPECT_DOUBLE_EQ(o.defocus->max_blur_px, 12.0);
}

TEST(EyeRenderer, TheFocusDecidesWhatIsSharpAndThePinholeEyeIgnoresIt) {
  Plaza p;
  EyeOptics pinhole_optics;
  EyeOptics lens_optics;
  lens_optics.defocus = world::DefocusParams{};
  EyeRenderer pinhole(pinhole_optics), lens(lens_optics);
  cv::Mat a, b, near, far;
  const EyeLens at_infinity{.zoom_mm = 25.0, .focus_dioptre = 0.0, .aperture_f_number = 1.2};
  const EyeLens at_1m{.zoom_mm = 25.0, .focus_dioptre = 1.0, .aperture_f_number = 1.2};
  ASSERT_EQ(pinhole.render(p.renderer, p.T, at_infinity, 1.0, a), world::Status::kOk);
  ASSERT_EQ(pinhole.render(p.renderer, p.T, at_1m, 1.0, b), world::Status::kOk);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);  // no lens: the focus changes nothing
  EXPECT_EQ(pinhole.last_max_blur_px(), 0.0);
  ASSERT_EQ(lens.render(p.renderer, p.T, at_1m, 1.0, near), world::Status::kOk);
  EXPECT_GT(lens.last_max_blur_px(), 5.0);
  ASSERT_EQ(lens.render(p.renderer, p.T, {.zoom_mm = 25.0, .focus_dioptre = 0.1, .aperture_f_number = 1.2}, 1.0, far),
            world::Status::kOk);
  // Focused at 10 m (the plaza's far side) the view is sharper than focused at 1 m, and
  // less sharp than the pinhole frame.
  EXPECT_GT(laplacian_energy(far), 2.0 * laplacian_energy(near));
  EXPECT_LT(laplacian_energy(far), laplacian_energy(a));
  // Deterministic.
  cv::Mat again;
  ASSERT_EQ(lens.render(p.renderer, p.T, at_1m, 1.0, again), world::Status::kOk);
  EXPECT_EQ(cv::norm(near, again, cv::NORM_INF), 0.0);
}

TEST(EyeRenderer, ExposureComesAfterTheBlurAndBadSettingsAreRefused) {
  Plaza p;
  EyeOptics o;
  o.defocus = world::DefocusParams{};
  o.reference_f_number = 4.0;
  EyeRenderer eye(o);
  // f/1.5 gains (4 / 1.5)² = 7.1: the bright sky saturates. Light goes through the lens first,
  // then the sensor saturates: the frame is the blurred pinhole frame, exposed. (Saturating
  // first and blurring after would give soft, grey-capped highlights: a different image.)
  const EyeLens lens{.zoom_mm = 25.0, .focus_dioptre = 1.0, .aperture_f_number = 1.5};
  cv::Mat frame;
  ASSERT_EQ(eye.render(p.renderer, p.T, lens, 0.0, frame), world::Status::kOk);
  cv::Mat pinhole, depth, blurred, expected, other_order;
  ASSERT_EQ(p.renderer.render(p.T, eye_camera(o, 25.0), 0.0, pinhole, &depth), world::Status::kOk);
  world::Defocus defocus;
  ASSERT_EQ(defocus.apply(pinhole, depth, eye_thin_lens(o, lens), blurred), world::Status::kOk);
  const double gain = eye_exposure_gain(o, 1.5, 0.0);
  blurred.convertTo(expected, CV_8UC3, gain);
  EXPECT_EQ(cv::norm(frame, expected, cv::NORM_INF), 0.0);
  cv::Mat saturated_first;
  pinhole.convertTo(saturated_first, CV_8UC3, gain);
  ASSERT_EQ(defocus.apply(saturated_first, depth, eye_thin_lens(o, lens), other_order), world::Status::kOk);
  EXPECT_GT(cv::norm(frame, other_order, cv::NORM_INF), 10.0);
  // The f-number sets the light: (4 / 8)² of it at f/8.
  cv::Mat bright, dim;
  ASSERT_EQ(eye.render(p.renderer, p.T, {.zoom_mm = 25.0, .focus_dioptre = 0.2, .aperture_f_number = 8.0}, 0.0, dim),
            world::Status::kOk);
  ASSERT_EQ(eye.render(p.renderer, p.T, {.zoom_mm = 25.0, .focus_dioptre = 0.2, .aperture_f_number = 4.0}, 0.0, bright),
            world::Status::kOk);
  EXPECT_NEAR(cv::mean(dim)[1], 0.25 * cv::mean(bright)[1], 2.0);
  cv::Mat kept = dim.clone();
  EXPECT_EQ(eye.render(p.renderer, p.T, {.zoom_mm = 25.0, .focus_dioptre = std::nan(""), .aperture_f_number = 4.0}, 0.0,
                       dim),
            world::Status::kNonFinite);
  EXPECT_EQ(eye.render(p.renderer, p.T, {.zoom_mm = -1.0, .focus_dioptre = 0.2, .aperture_f_number = 4.0}, 0.0, dim),
            world::Status::kInvalidArgument);
  EXPECT_EQ(cv::norm(dim, kept, cv::NORM_INF), 0.0);  // not written
}

}  // namespace
}  // namespace argus::camera
