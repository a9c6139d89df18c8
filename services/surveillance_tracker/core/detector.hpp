#pragma once
// Peripheral motion detection of seed 001 §2.1, written for speed: low-pass filter, image
// differencing frame to frame (and optionally against a running background), threshold,
// morphology, blobs with a minimum area. The same steps as common/vision/blobs.hpp
// (motion_mask + find_blobs, same DifferencingParams and Blob), but:
//  - all buffers are members, reused from frame to frame (vision::motion_mask allocates and
//    works in float on full-resolution frames);
//  - it works at a reduced resolution (DetectorParams::downscale, documented there) in 8 bit;
//  - differencing, the running background and the threshold are one fused pass;
//  - the foot point of a blob is found on the bottom row of its box only.
// Blobs come out in input pixels. OpenCV's connected components still allocates its small
// label tables internally; nothing else allocates once the image size is stable.

#include <opencv2/core.hpp>

#include <vector>

#include "common/vision/blobs.hpp"
#include "services/surveillance_tracker/core/params.hpp"

namespace argus::surveillance {

class MotionDetector {
 public:
  /// Throws argus::Error (usage) on parameters out of range.
  explicit MotionDetector(const DetectorParams& params);

  /// Detects the moving blobs of `frame` (CV_8UC1 grey, CV_8UC3 BGR or CV_8UC4 BGRA) against
  /// the previous frames. The first frame (and the first after a size change, which restarts
  /// the detector) gives no blobs. Returns false and changes nothing for an empty frame or
  /// another type.
  bool detect(const cv::Mat& frame, std::vector<vision::Blob>& blobs);

  /// Forgets all past frames and the background.
  void reset();

  /// Binary motion mask of the last frame at the working resolution (CV_8UC1, 0/255).
  [[nodiscard]] const cv::Mat& mask() const { return mask_; }
  /// Background of the last frame (CV_8UC1, working resolution); valid where known.
  [[nodiscard]] const cv::Mat& background() const { return background_; }
  [[nodiscard]] cv::Size working_size() const { return working_size_; }
  [[nodiscard]] cv::Size input_size() const { return input_size_; }
  [[nodiscard]] const DetectorParams& params() const { return params_; }

 private:
  void allocate(cv::Size input_size);
  void to_working_grey(const cv::Mat& frame);
  void fuse_masks(const cv::Mat& previous);
  void morphology();
  void extract_blobs(std::vector<vision::Blob>& blobs);

  DetectorParams params_;
  cv::Size input_size_;
  cv::Size working_size_;
  cv::Mat grey_full_, grey_small_;
  std::vector<cv::Mat> history_;  // ring of lag + 1 low-passed frames
  int head_ = -1;                 // slot of the newest frame in history_
  int frames_seen_ = 0;           // since the last reset, capped at lag + 1
  cv::Mat background_, stable_frames_, background_known_;
  cv::Mat mask_, morph_tmp_;
  cv::Mat open_kernel_, close_kernel_;
  cv::Mat labels_, stats_, centroids_;
};

}  // namespace argus::surveillance
