#pragma once
// Fine fixation of seed 001 §2.2: "A grey level cross-correlation tracker is used to achieve
// perfect fixation of both eyes. With this procedure the image of the target on the retinas
// is near the center of the fovea." The correlation itself is common/vision/correlation
// (zero-mean NCC with sub-pixel peak); here: where the target's template is in an eye's
// image, near a predicted position, as an offset from the image centre (the fixation error).
//
// Image centre: ((cols − 1) / 2, (rows − 1) / 2), the convention of vision::match_ncc for a
// template's centre; offsets x right, y down [px].

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "services/binocular_tracker/core/status.hpp"

namespace argus::gaze {

struct FixationParams {
  /// Side [px] of the square template cut from the fovea at fixation. Chosen: 32 px, half the
  /// 64 px fovea of the flow. >= 5, odd or even.
  int template_px = 32;
  /// The search covers ± this many px around the predicted position. Chosen: 24 px, the
  /// motion of a walker at 3 m over a few frames. >= 1.
  int search_radius_px = 24;
  /// A best NCC below this is "target not found". Chosen: 0.6. In (−1, 1).
  double min_score = 0.6;
  /// Acquisition after a gross saccade (acquire_moving_target): a pixel moved when its grey
  /// level changed by more than this between two frames, the background's shift
  /// compensated. Chosen: 20 grey levels (sensor noise is a few; a walker's edge some 50+). > 0.
  double acquire_change_grey = 20.0;
  /// Columns searched on each side of the image centre [px]. Chosen: 96 px: a 0.5 m walker
  /// at 7 m is 65 px wide with the 25 mm zoom (f = 909 px) and a cue 0.4 m off puts its far
  /// edge 85 px from the centre. >= 1.
  int acquire_window_px = 96;
  /// The widest template [px] (template_width widens the template_px square until it has
  /// horizontal structure). Chosen: 96 px, a 0.5 m walker at 5 m with its edges. >= template_px.
  int max_template_width_px = 96;
  /// Fewer moved pixels than this in the band's moved columns (half of a column or more
  /// changed): nothing moves there, and the target is taken where the saccade looked (the
  /// centre). Chosen: 20. >= 1.
  int acquire_min_moved_px = 20;
};

void validate(const FixationParams& p);

/// The template: a copy of the `width_px` (0: template_px) by template_px rectangle of
/// `image` centred `offset_px` from the image centre (the target as this eye sees it at
/// fixation; sub-pixel offsets interpolate). Empty for an image that fails check_image, is
/// smaller than the template, or when the rectangle leaves the image.
[[nodiscard]] cv::Mat fovea_template(const cv::Mat& image, const FixationParams& params,
                                     const Eigen::Vector2d& offset_px = Eigen::Vector2d::Zero(),
                                     int width_px = 0);

/// Where the target is after a gross saccade. Seed 001 §2.2 takes it at the fovea centre; the
/// saccade aims at the surveillance tracker's ground position, and a cue 0.2 m off at 8 m
/// puts a 0.5 m wide walker's centre 20-30 px beside the centre: a template cut there holds
/// the ground beside the walker, which the correlation then fixates (measured). What moves
/// between two frames, in the horizontal band of the template's height through the centre,
/// is the target. The head is still settling (the background moved 3-4 px between the two
/// frames, measured), so the background's shift is compensated: the head's prediction of it,
/// refined within ±2 px to the shift that leaves the smallest median difference (the
/// background fills most of the band). The changed columns
/// are grouped (gaps up to `join_gap_px`, about a target's width, so that the leading and
/// trailing edges of a plainly coloured walker join); the group nearest the centre is the
/// target: the template is centred on it (template_width then takes both its edges); a target
/// wider than max_template_width_px: the least move that puts the widest template inside it.
/// The template's width at `offset_px` from the centre of `image`: the narrowest of
/// template_px, template_px + 16, ... max_template_width_px whose horizontal structure
/// (the sum of squared horizontal gradients) is at least kMinHorizontalStructure of its
/// vertical and not nil: a template inside a plainly coloured or horizontally striped walker has almost
/// none, and the two eyes' matches slide along it (the aperture problem; measured: 10 % of
/// depth); the walker's edges give it. template_px for an image that fails check_image.
[[nodiscard]] int template_width(const cv::Mat& image, const Eigen::Vector2d& offset_px,
                                 const FixationParams& params);

struct TargetAcquisition {
  /// kOk; errors of check_image; kDegenerate for images that are not grey levels 0-255 (8-bit
  /// or float, both of one type), or when fewer than acquire_min_moved_px pixels moved (nothing
  /// to acquire); kSizeMismatch (the two images differ in size); kNonFinite (a NaN shift or gap).
  Status status = Status::kDegenerate;
  double offset_x_px = 0.0;  ///< the template's column − the image centre's [px]
  double width_px = 0.0;     ///< of the chosen group of moved columns [px]
  int moved_px = 0;          ///< moved pixels in the band's moved columns (all groups)
  Eigen::Vector2d background_shift_px = Eigen::Vector2d::Zero();  ///< refined, previous → current [px]
};

/// `predicted_shift_px`: the background's image motion from `previous` to `current` that the
/// head's own motion predicts [px] (from the two frames' head poses).
[[nodiscard]] TargetAcquisition acquire_moving_target(const cv::Mat& previous, const cv::Mat& current,
                                                      const Eigen::Vector2d& predicted_shift_px,
                                                      double join_gap_px, const FixationParams& params);

struct FixationMeasurement {
  /// kOk; errors of check_image for the image or the template; kSizeMismatch (the search
  /// region, clipped to the image, is smaller than the template); kNonFinite (NaN
  /// prediction); kDegenerate (a flat template or region: no correlation, or the best score
  /// is below min_score: the target was not found).
  Status status = Status::kDegenerate;
  Eigen::Vector2d error_px = Eigen::Vector2d::Zero();  ///< target centre − image centre [px]
  double score = 0.0;                                  ///< best NCC, −1..1 (0 if flat)
};

/// Finds `target_template` in `image` within search_radius_px of `predicted_error_px` (an
/// offset from the image centre; 0 after a saccade).
[[nodiscard]] FixationMeasurement measure_fixation(const cv::Mat& image, const cv::Mat& target_template,
                                                   const Eigen::Vector2d& predicted_error_px,
                                                   const FixationParams& params);

}  // namespace argus::gaze
