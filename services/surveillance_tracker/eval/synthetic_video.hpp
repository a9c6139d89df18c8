#pragma once
// Test videos with known tracks for the surveillance tracker, made to differ from the plaza
// it was built on (issue 23): a real photograph or the median of a real video as the static
// scene, seen by a fixed camera above a ground plane; people of several looks (plain clothes,
// textured, dark, bright) whose size follows the perspective, walking in and out at the
// left, right and bottom borders (from wholly outside the image) and at the far end of the
// walking band (inside the image, where they are small), crossing each other, meeting and standing together, pausing, one already in view
// in the first frame; soft shadows at their feet, global flicker, sensor noise and JPEG
// compression. Every frame comes with the truth: each person's box (the drawn pixels inside
// the image) and the fraction of the person that is visible (inside the image and not
// hidden by a nearer person).
//
// Deterministic: the same scene and frame index give the same pixels and truth (noise from a
// cv::RNG seeded by the scene seed and the frame index). Pure: no files (the backgrounds are
// given as images; eval_sets.hpp reads the ones of opencv-doc). The camera model is the
// textbook pinhole above a plane, kept here beside the truth it produces (common/world's
// renderer draws 3-D worlds, not people on photographs).

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace argus::surveillance::eval {

enum class Look : uint8_t { kPlain = 0, kTextured = 1, kDark = 2, kBright = 3 };
[[nodiscard]] const char* to_string(Look look);

/// A point of a walk on the ground [m]; on arrival the person stands for `pause_s`.
struct Waypoint {
  Eigen::Vector2d ground_m = Eigen::Vector2d::Zero();
  double pause_s = 0.0;
};

struct Person {
  uint64_t id = 0;  ///< >= 1
  Look look = Look::kPlain;
  double height_m = 1.75;
  double speed_mps = 1.3;
  double start_s = 0.0;  ///< at waypoint 0 from this time (invisible before it)
  std::vector<Waypoint> path;  ///< >= 1; the person is gone after the last one (plus its pause)
  cv::Vec3b coat_bgr{90, 90, 90}, trousers_bgr{60, 60, 60}, skin_bgr{120, 150, 190};
  double texture_period = 0.07;  ///< stripes of kTextured, as a fraction of the body height
};

/// Fixed camera at `height_m` above the ground origin, looking along +y, pitched down by
/// `tilt_deg`, no roll; pinhole with the principal point at the image centre.
struct CameraRig {
  cv::Size size{384, 288};
  double height_m = 6.0;
  double tilt_deg = 30.0;
  double focal_px = 330.0;
};

struct Disturbances {
  double noise_sigma = 0.0;       ///< [grey levels] Gaussian sensor noise per channel
  double flicker = 0.0;           ///< relative amplitude of the global gain's slow swing and jitter
  double brightness_step = 0.0;   ///< relative size of sudden gain steps (lights), 0: none
  int jpeg_quality = 0;           ///< 1..100: each frame JPEG-compressed; 0: none
  double shadow_strength = 0.0;   ///< 0: none; else the ground under a person is darkened by this fraction
};

struct Scene {
  std::string name;
  uint64_t seed = 0;
  double fps = 10.0;
  int frames = 300;
  CameraRig camera;
  cv::Mat background_bgr;  ///< CV_8UC3 of camera.size
  std::vector<Person> people;
  Disturbances disturbances;
};

struct TruthBox {
  uint64_t id = 0;
  cv::Rect2d box_px;     ///< the person's pixels inside the image (occluded ones included)
  double visible = 0.0;  ///< visible pixels / all the person's pixels, in [0, 1]
  bool paused = false;   ///< standing still in this frame
};

struct Frame {
  int index = 0;
  int64_t stamp_ns = 0;
  cv::Mat bgr;
  std::vector<TruthBox> truth;  ///< people with at least one pixel in the image
};

/// Ground point [m] -> pixel, and the ground point seen at a pixel (nullopt-like: false when
/// the pixel looks above the horizon).
[[nodiscard]] Eigen::Vector2d project(const CameraRig& rig, const Eigen::Vector3d& world_m);
[[nodiscard]] bool ground_at_pixel(const CameraRig& rig, const Eigen::Vector2d& pixel, Eigen::Vector2d& ground_m);

/// Where a person is at time t: false when not in the scene (before start, after the end).
[[nodiscard]] bool person_at(const Person& p, double t_s, Eigen::Vector2d& ground_m, double& walked_m, bool& paused);

/// Renders frame `index` (stamp index / fps). Throws argus::Error (usage) on a scene whose
/// background does not match the camera size.
[[nodiscard]] Frame render(const Scene& scene, int index);

/// What a generated clip contains, chosen from the seed (see make_scene).
struct SceneRecipe {
  std::string name;
  cv::Mat background_bgr;  ///< any size: cover-cropped and resized to the camera
  double fps = 10.0;
  int frames = 300;
  Disturbances disturbances;
  /// Camera ranges (a value is drawn from each per clip).
  double min_tilt_deg = 22.0, max_tilt_deg = 38.0;
  double min_height_m = 4.5, max_height_m = 8.0;
  double min_focal_px = 300.0, max_focal_px = 420.0;
  double min_speed_mps = 0.6, max_speed_mps = 1.8;
  int extra_walkers = 2;  ///< besides the crossing pair, the meeting pair, the pauser
  bool person_in_first_frame = true;
};

/// One clip of `recipe` from `seed`: a crossing pair, a meeting pair that stands together
/// and parts, a person who pauses, `extra_walkers` others in every direction (near-far too),
/// optionally one in view in the first frame; looks, sizes, speeds and times from the seed.
[[nodiscard]] Scene make_scene(const SceneRecipe& recipe, uint64_t seed);

}  // namespace argus::surveillance::eval
