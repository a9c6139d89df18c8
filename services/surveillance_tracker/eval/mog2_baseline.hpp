#pragma once
// The peer a user would pick instead of argus-surveillance (issue 23's baseline): OpenCV's
// BackgroundSubtractorMOG2 with its defaults (shadows detected and dropped), an opening and
// a closing, external contours as detections, and a greedy IoU tracker. No tuning: the
// numbers below are the usual ones of such a script, not chosen on our sets.

#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>

#include <cstdint>
#include <vector>

#include "services/surveillance_tracker/core/mot_metrics.hpp"

namespace argus::surveillance::eval {

class Mog2IouTracker {
 public:
  Mog2IouTracker();
  /// One frame (any 8-bit image MOG2 takes); `confirmed` gets the boxes of the confirmed
  /// tracks that have a detection in this frame.
  void step(const cv::Mat& frame, std::vector<MotBox>& confirmed);

 private:
  struct Track {
    uint64_t id;
    cv::Rect2d box;
    int hits = 1, misses = 0;
  };
  cv::Ptr<cv::BackgroundSubtractorMOG2> mog2_;
  cv::Mat mask_, open_, close_;
  std::vector<Track> tracks_;
  uint64_t next_id_ = 1;
};

}  // namespace argus::surveillance::eval
