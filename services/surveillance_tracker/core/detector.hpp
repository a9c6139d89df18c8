#pragma once
// Peripheral motion detection of seed 001 §2.1, written for speed: low-pass filter, image
// differencing frame to frame and against a background, threshold, morphology, blobs with a
// minimum area. The seed differences frames; issue 23 showed on held-out video what that
// alone gives on people in plain clothes (the inside of a uniform coat does not change, so a
// person comes out as a head and two legs): the background here is selectively updated
// (never under the foreground), compensated for the global gain, with shadows optionally
// removed, and the parts of one object grouped by geometry. Frame differencing stays for what
// it is good at: which pixels change (a ghost or a thing put down does not).
// The same steps as common/vision/blobs.hpp (motion_mask + find_blobs, same
// DifferencingParams and Blob), but:
//  - all buffers are members, reused from frame to frame (vision::motion_mask allocates and
//    works in float on full-resolution frames);
//  - it works at a reduced resolution (DetectorParams::downscale, documented there) in 8 bit,
//    the background in 8.8 fixed point;
//  - differencing, the background, its update and the thresholds are one fused pass;
//  - the foot point of a blob is found on the bottom row of its box only.
// Blobs come out in input pixels. OpenCV's connected components still allocates its small
// label tables internally; nothing else allocates once the image size is stable.

#include <opencv2/core.hpp>

#include <span>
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
  /// the detector) gives no blobs and is the first background. `keep` [input px]: boxes whose
  /// still foreground must not be absorbed into the background after
  /// background_absorb_frames (the tracker's people who stopped); the ghost test
  /// (DetectorParams::ghost_edge_ratio) applies inside them too. Returns false and changes nothing for an empty frame or another type.
  bool detect(const cv::Mat& frame, std::vector<vision::Blob>& blobs, std::span<const cv::Rect2d> keep = {});

  /// Still components found to be ghosts and absorbed into the background, since the start.
  [[nodiscard]] uint64_t ghosts() const { return ghosts_; }
  /// The global gain estimated on the last frame (frame / background; 1 without compensation).
  [[nodiscard]] double gain() const { return gain_; }

  /// Forgets all past frames and the background.
  void reset();

  /// The last frame, grey, low-passed, at the working resolution (CV_8UC1; before the first
  /// frame and after reset(), the mask instead: check frame sizes before use).
  [[nodiscard]] const cv::Mat& current() const { return head_ >= 0 ? history_[static_cast<std::size_t>(head_)] : mask_; }
  /// Binary motion mask of the last frame at the working resolution (CV_8UC1, 0/255).
  [[nodiscard]] const cv::Mat& mask() const { return mask_; }
  /// Background after the last frame (CV_16UC1, working resolution, grey level x 256, before
  /// the gain).
  [[nodiscard]] const cv::Mat& background() const { return background_; }
  [[nodiscard]] cv::Size working_size() const { return working_size_; }
  [[nodiscard]] cv::Size input_size() const { return input_size_; }
  [[nodiscard]] const DetectorParams& params() const { return params_; }

 private:
  void allocate(cv::Size input_size);
  void to_working_grey(const cv::Mat& frame);
  void estimate_gain();
  void draw_keep(std::span<const cv::Rect2d> keep);
  void fuse_masks(const cv::Mat& previous);
  void morphology();
  void extract_blobs(std::vector<vision::Blob>& blobs);
  void group_parts(std::vector<vision::Blob>& blobs) const;
  [[nodiscard]] bool is_ghost(int label, const cv::Rect& box) const;
  void absorb(int label, const cv::Rect& box);

  DetectorParams params_;
  cv::Size input_size_;
  cv::Size working_size_;
  cv::Mat grey_full_, grey_small_;
  std::vector<cv::Mat> history_;  // ring of lag + 1 low-passed frames
  int head_ = -1;                 // slot of the newest frame in history_
  int frames_seen_ = 0;           // since the last reset, capped at lag + 1
  cv::Mat background_;      // CV_16UC1, 8.8 fixed point, gain-normalised
  cv::Mat still_frames_;    // CV_8UC1: consecutive frames foreground and unchanged
  cv::Mat keep_;            // CV_8UC1: 0xFF inside the boxes to keep
  cv::Mat moving_;          // CV_8UC1: 0xFF where the frame changed (frame differencing)
  double gain_ = 1.0;
  double previous_gain_ = 1.0;  // of the frame `lag` back
  uint64_t ghosts_ = 0;
  std::vector<double> gains_;   // ring beside history_
  cv::Mat mask_, morph_tmp_;
  cv::Mat open_kernel_, close_kernel_;
  cv::Mat labels_, stats_, centroids_;
  std::vector<int> moving_count_;  // changed pixels per component label
};

}  // namespace argus::surveillance
