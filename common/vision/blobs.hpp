#pragma once
// Peripheral motion detection of seed 001 §2.1: both frames low-pass filtered, image
// differencing, a threshold, morphology, and the connected components of the result as blobs
// (area, centroid, bounding box, and the bottom point that the ground-plane mapping uses).

#include <opencv2/core.hpp>

#include <vector>

namespace argus::vision {

struct DifferencingParams {
  /// [px] σ of the Gaussian low-pass applied to both frames first (seed: "all the images are
  /// low-pass filtered"; the value is ours). 0: no filter. >= 0.
  double lowpass_sigma_px = 1.5;
  /// [grey levels] |A - B| above this is motion. > 0.
  double threshold = 20.0;
  /// [px] Side of the square structuring element of an opening (removes specks) and of a
  /// closing after it (fills holes, joins parts of one body). 0: skip. >= 0, odd or 0.
  int open_px = 3;
  int close_px = 7;
  /// [px²] Smaller components are dropped. >= 1.
  int min_area_px = 30;
};

struct Blob {
  int area_px = 0;              ///< pixels of the component
  cv::Point2d centroid_px;      ///< mean of its pixel positions (x right, y down)
  cv::Rect bounding_box;        ///< [px]
  cv::Point2d bottom_px;        ///< mean x of its lowest row, and that row (the foot point)
  /// Pixels of the component that changed against an earlier frame (the surveillance
  /// detector's frame_difference_lag back): it tells a moving object from a still one. Not
  /// computed by find_blobs (0): the surveillance tracker confirms no track on such blobs
  /// unless its confirm_motion_hits is 0.
  int moving_px = 0;
};

/// `b` folded into `a` (parts of one object): areas and changed pixels add, the centroid is
/// area-weighted, the box is the union, the foot point is the lower one's (on the same row,
/// within half a pixel: area-weighted x).
void fold_into(Blob& a, const Blob& b);

/// Binary motion mask (CV_8UC1, 0 or 255) of the two frames.
/// @throws argus::Error (kUsage) on empty, NaN or differently sized frames or bad params.
[[nodiscard]] cv::Mat motion_mask(const cv::Mat& frame_a, const cv::Mat& frame_b,
                                  const DifferencingParams& params);

/// 8-connected components of `mask` (CV_8UC1, non-zero = set) with at least `min_area_px`
/// pixels, in raster order of their first pixel.
/// @throws argus::Error (kUsage) on an empty mask of another type or min_area_px < 1.
[[nodiscard]] std::vector<Blob> find_blobs(const cv::Mat& mask, int min_area_px);

/// motion_mask() then find_blobs(): the moving blobs between two frames of a static camera.
[[nodiscard]] std::vector<Blob> detect_moving_blobs(const cv::Mat& frame_a, const cv::Mat& frame_b,
                                                    const DifferencingParams& params);

}  // namespace argus::vision
