#pragma once
// The surveillance scenario's gaze loop in one process, without DDS: the plaza world with one
// scripted walker (known id), the head plant of vehicle_dynamics (head_plant.hpp) stepping at
// physics_rate_hz, both eyes rendered from each head state through argus-camera's model of
// the eyes (services/camera_source/core/eye_optics.hpp: the zoom's focal length, the
// aperture's exposure, the lens' defocus when on), and the GazeTracker closing the loop:
//
//   head state k ──► render left/right (eye poses of pan_tilt_head.hpp, t_k) ──► tracker.step
//        ▲                                                                          │
//        └── plant steps, each 10 ms command applied at its stamp ◄── commands ─────┘
//
// The cue is the walker's true ground position and velocity, given every frame while the
// walker is inside the critical area (what the surveillance tracker publishes after an
// intrusion), from cue_start_s on. Everything is scored against the world's ground truth and
// never given to the tracker. Deterministic: no threads, no clock.
//
// Aperture: the exposure model of eye_optics.hpp, brightness · (reference_f_number / N)²,
// saturating at 255 (the hill of seed 001 Fig. 10: the variance grows with the light until the
// highlights clip).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/world/scene.hpp"
#include "services/camera_source/core/eye_optics.hpp"
#include "services/binocular_tracker/core/gaze_tracker.hpp"
#include "world.pb.h"

namespace argus::gaze {

struct GazeLoopParams {
  /// The world; default_plaza_world() when it has no plaza person.
  config::WorldConfig world;
  /// Boxes added to the scene (a pillar between the head and the walker).
  std::vector<world::Box> extra_boxes;
  uint32_t target_id = 100;
  // The eyes, as synthetic:stereo_head: 320x240 on a 2/3-inch sensor, exposure 1 at f/4 (the
  // aperture the head starts at), pinhole frames unless eyes.defocus is set.
  camera::EyeOptics eyes{.width_px = 320, .height_px = 240, .sensor_width_mm = 8.8, .reference_f_number = 4.0,
                         .brightness = 1.0, .brightness_change_s = -1.0, .brightness_after = 1.0, .defocus = {}};
  // The head: TRICLOPS geometry on a base 1.5 m above the ground at the south end of the plaza,
  // looking north (base x = world +y).
  kinematics::PanTiltHeadGeometry geometry = default_head_geometry();
  dynamics::HeadParams head = dynamics::triclops_head_params();
  double initial_pan_rad = 0.0;
  double initial_tilt_rad = 0.0;
  double physics_rate_hz = 1000.0;
  double frame_rate_hz = 25.0;
  double duration_s = 6.0;
  /// Cues from this time on, while the walker's ground position is inside the critical area.
  double cue_start_s = 0.3;
  /// From cue_offset_from_s on (< 0: never) the cued track's ground position is off by
  /// cue_offset_m (a track of the walker's upper body, or a fragment); with
  /// truth_as_other_track the walker's true position comes as another track (id target_id + 1).
  double cue_offset_from_s = -1.0;
  Eigen::Vector2d cue_offset_m = Eigen::Vector2d::Zero();
  bool truth_as_other_track = false;
  Eigen::Vector2d critical_min_m{-20.0, -10.0};
  Eigen::Vector2d critical_max_m{20.0, 15.0};
  /// The tracker (its geometry and head are overwritten by the fields above).
  GazeTrackerSetup tracker = default_tracker_setup();

  [[nodiscard]] static kinematics::PanTiltHeadGeometry default_head_geometry();
  [[nodiscard]] static GazeTrackerSetup default_tracker_setup();
};

/// The plaza without random people and one walker (id 100) on `waypoints` at speed_mps,
/// back and forth.
[[nodiscard]] config::WorldConfig plaza_world(const std::vector<Eigen::Vector2d>& waypoints,
                                              double speed_mps = 1.3);

/// The polyline through `corners` with each inner corner replaced by a circular arc of
/// `radius_m` (points every ~0.1 m): a walker turns, it does not change direction in one step.
[[nodiscard]] std::vector<Eigen::Vector2d> rounded_path(const std::vector<Eigen::Vector2d>& corners,
                                                        double radius_m = 1.0);

/// A thin pillar standing on the ground, centred at (x, y).
[[nodiscard]] world::Box pillar(double x_m, double y_m, double side_m = 0.12, double height_m = 2.5);


struct GazeLoopFrame {
  double t_s = 0.0;
  GazeStatus status;
  bool tracked_point_known = false;  ///< the truth of the fixated surface point is known
  bool tracked_point_in_view = false;  ///< it projects inside both images and is not hidden
  Eigen::Vector2d true_left_error_px = Eigen::Vector2d::Zero();   ///< its projection [px]
  Eigen::Vector2d true_right_error_px = Eigen::Vector2d::Zero();  ///< from the principal point
  Eigen::Vector2d true_own_velocity_px_s = Eigen::Vector2d::Zero();  ///< left eye, head still
  double true_depth_m = 0.0;         ///< its D (from the baseline, in the neck frame) [m]
  Eigen::Vector3d true_point_world_m = Eigen::Vector3d::Zero();
  bool target_in_left_image = false; ///< the walker's chest centre projects inside the left image
  double aperture_f_number = 0.0;    ///< the plant's
  double left_grey_variance = 0.0;
};

struct GazeLoopResult {
  std::vector<GazeLoopFrame> frames;
  std::vector<GazeTransition> transitions;
  double first_cue_s = -1.0;
  double fixated_s = -1.0;  ///< first Fixation → Pursuit transition
  /// FNV-1a of every command sent (stamps, modes, values, lens), in order.
  uint64_t command_digest = 0;
  uint64_t command_count = 0;
  GazeTrackerCounters counters;
  double lens_fit_rms_m = 0.0;
};

/// Sees every frame (the images as given to the tracker, its output, the truth); the
/// references are valid during the call only. For tools and diagnostics.
using GazeLoopObserver =
    std::function<void(const StereoFrame& frame, const GazeOutput& out, const GazeLoopFrame& truth)>;

/// Runs the loop. Throws argus::Error (usage) for bad params.
[[nodiscard]] GazeLoopResult run_gaze_closed_loop(const GazeLoopParams& params,
                                                  const GazeLoopObserver& observer = {});

/// One line per transition and the per-frame table (t, state, errors, depth), for tools.
[[nodiscard]] std::string format_result(const GazeLoopResult& r, bool frames = false);

}  // namespace argus::gaze
