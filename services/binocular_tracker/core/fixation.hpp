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
};

void validate(const FixationParams& p);

/// The template: a copy of the centred template_px square of `image` (the target as this eye
/// sees it at fixation). Empty for an image that fails check_image or is smaller than the
/// template.
[[nodiscard]] cv::Mat fovea_template(const cv::Mat& image, const FixationParams& params);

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
