#pragma once
// Parameters of the surveillance tracker core (seed 001 §2.1: peripheral motion detection by a
// fixed wide-angle camera, one α-β filter per blob, ground-plane homography, critical areas).
// The seed gives the method but no numbers; every value below is ours and says why. The
// service config (lead's node) maps its proto fields one to one onto these structs.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/estimation/alpha_beta.hpp"
#include "common/vision/blobs.hpp"

namespace argus::surveillance {

struct DetectorParams {
  /// Low-pass, threshold, morphology and minimum blob area of seed 001 §2.1, as in
  /// common/vision/blobs.hpp. All pixel sizes here are at the WORKING resolution (input /
  /// downscale), `threshold` is the frame-to-frame difference threshold [grey levels].
  vision::DifferencingParams differencing{.lowpass_sigma_px = 1.0, .threshold = 15.0, .open_px = 3,
                                          .close_px = 5, .min_area_px = 15};
  /// Integer factor by which the grey image is reduced (box average, cv::INTER_AREA) before
  /// everything else. 1, 2 or 4. Why it is allowed: the seed low-pass filters every image
  /// before differencing, so the detail a reduction removes is removed anyway; the seed's goal
  /// here is "detection of critical area intrusion", not precise shape. 2 keeps a 768x576
  /// frame at 384x288, where a walking person is still tens of pixels (and 4x fewer pixels
  /// make the 500 frames/s target of the issue). Outputs are in INPUT pixels.
  int downscale = 2;
  /// Frame-to-frame differencing (seed 001 §2.1) against the frame `frame_difference_lag`
  /// frames back. 1 = the previous frame (the seed's). Choose the lag so that a target moves
  /// a few working pixels in it: at 30 Hz a distant walker moves a fraction of a pixel per
  /// frame and would look still (the plaza test uses 6 at 30 Hz; vtest at 10 Hz needs 1).
  bool frame_differencing = true;
  int frame_difference_lag = 1;
  /// Differencing against a running background (the option). A pixel whose
  /// difference to the frame `frame_difference_lag` back stayed at or below
  /// `differencing.threshold` for `background_stable_frames` frames in a row takes its
  /// current value as background (a still pixel is background; this also absorbs slow light changes). Where a pixel has a
  /// background, |frame − background| alone decides (a sharper silhouette and foot point than
  /// frame differencing, which also marks the strip a target has just left); until it has
  /// one, frame differencing decides, so a target present in the first frame leaves no lasting
  /// "ghost". Warm-up: the first lag + `background_stable_frames` frames. The price: a uniform
  /// target that stays still on a pixel that long becomes background there.
  bool background = true;
  /// [grey levels] |frame − background| above this is foreground. > 0.
  double background_threshold = 20.0;
  /// [frames] 2..254. Longer: a slow uniform target is less likely absorbed; shorter: a
  /// shorter warm-up and quicker recovery after a scene change.
  int background_stable_frames = 30;
  /// At most this many blobs per frame, the largest kept (a flicker of the whole image must
  /// not make thousands of tracks). >= 1.
  int max_blobs = 64;
};

struct TrackerParams {
  /// α-β filter of each track on its blob centroid in the image [px] (seed 001 §2.1). The
  /// gate of the filter itself is not used: gating is done on the assignment cost.
  estimation::AlphaBetaParams image_filter{
      .alpha = 0.6, .beta = 0.2, .gate_radius = std::numeric_limits<double>::infinity()};
  /// α-β filter of each track's ground position [m] (its ground velocity).
  estimation::AlphaBetaParams ground_filter{
      .alpha = 0.5, .beta = 0.1, .gate_radius = std::numeric_limits<double>::infinity()};
  /// [px, input] Gate: a blob farther than this from a track's predicted centroid cannot be
  /// assigned to it. A walker moves a few px per frame; 40 px also covers a blob that jumps
  /// when it merges or splits.
  double gate_px = 40.0;
  /// Hits (assigned frames, not necessarily consecutive) that confirm a tentative track.
  int confirm_hits = 4;
  /// A tentative track is deleted after this many consecutive misses (spurious blobs die fast).
  int tentative_max_misses = 2;
  /// A confirmed track becomes lost after this many consecutive misses ...
  int lost_after_misses = 5;
  /// ... and is deleted after this many (>= lost_after_misses). A lost track that gets a blob
  /// again within that time is confirmed again under the same id.
  int delete_after_misses = 15;
  /// An unassigned blob whose centroid lies inside the (grown) box of a confirmed track does
  /// not start a track: it is a fragment of that target (head split from legs).
  bool suppress_fragment_births = true;
  /// [px, input] Margin by which a confirmed track's box is grown for that test.
  double fragment_margin_px = 4.0;
  /// [s] dt beyond this is a gap, not motion: the filters predict nothing across it (a track
  /// would otherwise be carried off by velocity x an hour when the wall clock steps ahead).
  double max_stamp_gap_s = 2.0;
};

struct GroundParams {
  /// >= 4 correspondences image [px, input resolution] <-> ground [m] (set-up of seed 001
  /// §2.1). Both empty: no ground plane (ground fields of tracks invalid, no zones).
  std::vector<Eigen::Vector2d> image_points_px;
  std::vector<Eigen::Vector2d> ground_points_m;
};

/// A critical area (seed 001 §2.1): a simple polygon on the ground plane.
struct CriticalArea {
  uint32_t id = 0;
  std::string name;
  std::vector<Eigen::Vector2d> polygon_m;  ///< >= 3 vertices, ground frame [m], either order
};

struct ZoneParams {
  std::vector<CriticalArea> areas;
  /// [frames] Inertia against flicker: a track must be inside (outside) for this many
  /// consecutive frames before an intrusion (exit) is raised. >= 1.
  int inertia_frames = 2;
};

struct SurveillanceParams {
  DetectorParams detector;
  TrackerParams tracker;
  GroundParams ground;
  ZoneParams zones;
};

/// Throws argus::Error (usage) naming the first field out of range. Called by the
/// constructors; exposed so that a node can check a config before building anything.
void validate(const SurveillanceParams& params);
/// The parts alone (each component checks its own at construction).
void validate(const DetectorParams& params);
void validate(const TrackerParams& params);
void validate(const ZoneParams& params);

}  // namespace argus::surveillance
