#pragma once
// The pure core of argus-surveillance (seed 001 §2.1, issue 7): per frame of the fixed
// wide-angle camera, motion detection → blobs → α-β tracks with global assignment → ground
// positions through the homography → critical-area intrusion and exit events. No DDS, no
// clock, no I/O, no threads: the node gives it a frame and its stamp and publishes the result.
// Deterministic: the same frames and stamps give identical results.

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "common/estimation/homography.hpp"
#include "services/surveillance_tracker/core/detector.hpp"
#include "services/surveillance_tracker/core/params.hpp"
#include "services/surveillance_tracker/core/tracker.hpp"
#include "services/surveillance_tracker/core/types.hpp"
#include "services/surveillance_tracker/core/zones.hpp"

namespace argus::surveillance {

class SurveillanceTracker {
 public:
  /// Validates `params` and fits the ground plane. Throws argus::Error (usage) on a field out
  /// of range or point pairs that give no homography (degenerate, non-finite).
  explicit SurveillanceTracker(const SurveillanceParams& params);

  /// One frame (CV_8UC1 grey, CV_8UC3 BGR or CV_8UC4 BGRA, 8 bit) at `stamp_ns`. A frame of
  /// another type or empty is counted and skipped (frame_ok false, tracks unchanged, no
  /// events); a new image size restarts the detector. The reference stays valid until the
  /// next call.
  const FrameResult& step(const cv::Mat& bgr_or_grey, int64_t stamp_ns);

  [[nodiscard]] const FrameResult& last() const { return result_; }
  [[nodiscard]] const Counters& counters() const { return counters_; }
  [[nodiscard]] const SurveillanceParams& params() const { return params_; }
  /// The fitted map, or null without ground points.
  [[nodiscard]] const estimation::GroundPlaneMap* ground_map() const { return ground_ ? &*ground_ : nullptr; }
  /// RMS of the ground fit over the given pairs [m] (0 without ground points).
  [[nodiscard]] double ground_fit_rms_m() const { return ground_rms_m_; }
  [[nodiscard]] const MotionDetector& detector() const { return detector_; }

 private:
  SurveillanceParams params_;
  std::optional<estimation::GroundPlaneMap> ground_;
  double ground_rms_m_ = 0.0;
  MotionDetector detector_;
  std::unique_ptr<MultiTargetTracker> tracker_;  // holds a pointer to ground_: built after it
  ZoneMonitor zones_;
  Counters counters_;
  FrameResult result_;
  std::vector<cv::Rect2d> keep_;  // boxes the detector must not absorb (reused)
};

}  // namespace argus::surveillance
