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
  /// frames back: the mask when `background` is off; with it on, only which pixels changed
  /// (Blob::moving_px), and `frame_differencing` does not matter. 1 = the previous frame (the seed's). Choose the lag so that a target moves
  /// a few working pixels in it: at 30 Hz a distant walker moves a fraction of a pixel per
  /// frame and would look still (the plaza test uses 6 at 30 Hz; vtest at 10 Hz needs 1).
  bool frame_differencing = true;
  int frame_difference_lag = 1;
  /// Background subtraction with selective update (issue 23): the background is the first
  /// frame, then a running average with `background_learning_rate` of every pixel that is not
  /// foreground (a person's pixels never leak into it, however uniform the coat or however
  /// long they stand). |frame − gain · background| > `background_threshold` is foreground;
  /// frame differencing decides only where it is off. What frame differencing still does:
  /// it tells the pixels that change (Blob::moving_px), which tells a person from a "ghost"
  /// (the background where someone stood in the first frame) and from a thing put down.
  bool background = true;
  /// [grey levels] |frame − gain · background| above this is foreground. > 0.
  double background_threshold = 20.0;
  /// Per frame, the weight of the new frame in the background where it is background
  /// (0.05: a time constant of 20 frames, 2 s at 10 Hz: slow light drifts are followed, a
  /// person walking through at 1 px per frame is not learnt). In (0, 1].
  double background_learning_rate = 0.05;
  /// [frames] Foreground that has not changed for this many frames, outside the boxes the
  /// tracker asks to keep (detect()'s `keep`: its moving, confirmed tracks), becomes
  /// background at once: ghosts, things put down, a region the light has changed. A tracked
  /// person who stops is kept. 2..254.
  int background_absorb_frames = 20;
  /// Ghosts (the background where someone stood in the first frame, or where a thing stood
  /// long enough to be learnt and left): a component of which fewer than 2 % of the pixels
  /// changed is a ghost when the frame has fewer edges along its outline than
  /// `ghost_edge_ratio` times what the background has there; its pixels become background at
  /// once and it is no blob. A real object that stands keeps its outline in the frame.
  /// 0 = off (ghosts are absorbed after background_absorb_frames only). In [0, 10].
  double ghost_edge_ratio = 1.0;
  /// Global gain compensation: the ratio frame / background over the pixels that were
  /// background in the previous frame scales the background before the comparison (flicker,
  /// auto exposure, a light switched on). Clamped to [0.5, 2].
  bool gain_compensation = true;
  /// Shadows (grey images: only the ratio is known): a pixel darker than the background by a
  /// ratio in [shadow_ratio_min, shadow_ratio_max] is not foreground. 0 = off. The price, as
  /// in MOG2: a coat a little darker than the ground behind it is taken for a shadow there.
  double shadow_ratio_min = 0.0;
  double shadow_ratio_max = 0.9;
  /// Grouping by geometry (a person's parts come apart where their clothes match the scene):
  /// two blobs whose columns overlap by at least half the narrower one, with a vertical gap
  /// of at most `group_gap_frac` times the taller one, are one object, unless their union box
  /// would be wider than `group_max_width_over_height` times its height (people side by side
  /// stay apart: their columns do not overlap; one above the other far apart: the gap).
  /// group_gap_frac 0 = no grouping.
  double group_gap_frac = 0.3;
  double group_max_width_over_height = 1.2;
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
  /// Fragments joined before the assignment (issue 23): blobs lying for at least
  /// `merge_inside_fraction` of their box inside exactly one confirmed track's predicted box
  /// (grown by fragment_margin_px) are one measurement of that track, so its box stays the
  /// whole person when the detector sees them in parts. 0 = off. In [0, 1].
  double merge_inside_fraction = 0.7;
  /// Occlusion groups: a blob over at least half of the predicted boxes of two or more
  /// confirmed tracks, and larger than `group_area_ratio` times the largest of them, is the
  /// group (two people who meet or cross), not a measurement of one of them. Each finds its
  /// part in it by mean shift of its predicted box on the foreground mask (when the tracker is
  /// given one), else is predicted inside it (velocity decaying by `group_velocity_decay` per
  /// frame); neither counts a miss while the group lasts, and the assignment takes them up
  /// when it parts. 0 = off (the nearest track takes the group's blob).
  double group_area_ratio = 1.4;
  double group_velocity_decay = 0.8;
  /// A tentative track is confirmed only after this many hits on blobs whose pixels changed
  /// (Blob::moving_px >= motion_min_fraction of its area): the background where someone stood
  /// (a ghost) or a thing put down does not move, and makes no track. 0 = off.
  int confirm_motion_hits = 2;
  /// [frames] A confirmed track's box keeps its still pixels out of the background (a person
  /// who stops) until its blobs have not changed for this many frames in a row (15 s at
  /// 10 Hz: then it is a thing left there, absorbed, and the track ends). >= 1.
  int keep_still_frames = 150;
  /// Appearance in the assignment cost (issue 23: identity through crossings): distance +
  /// appearance_weight · gate_px · (1 − Bhattacharyya coefficient) of the grey-level
  /// histograms (16 bins) of the track's foreground pixels (a running mean) and of the
  /// blob's. The gate stays on distance alone. 0 = off. In [0, 10].
  double appearance_weight = 1.0;
  double motion_min_fraction = 0.05;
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
