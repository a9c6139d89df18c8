#pragma once
// CLEAR MOT metrics (Bernardin & Stiefelhagen, "Evaluating Multiple Object Tracking
// Performance: The CLEAR MOT Metrics", 2008) and the identity metrics IDF1/IDP/IDR (Ristani
// et al., "Performance Measures and a Data Set for Multi-Target, Multi-Camera Tracking",
// 2016), on ground positions or on image boxes. Per frame:
//  1. a correspondence (truth o, hypothesis h) of the previous frame is kept if both are
//     still there and closer than the threshold;
//  2. the remaining truths and hypotheses are matched by a minimum-cost assignment on their
//     distance, pairs farther than the threshold forbidden (assignment.hpp);
//  3. a new match of o to a hypothesis other than the one it was last matched to (in any
//     earlier frame) is an id switch (mismatch);
//  4. unmatched truths are misses, unmatched hypotheses false positives.
// MOTA = 1 − Σ(misses + false positives + id switches) / Σ truths;
// MOTP = Σ distance of matches / Σ matches.
// IDF1: every truth id is matched to at most one hypothesis id for the WHOLE sequence (a
// global assignment maximising the frames in which the pair is within the threshold, IDTP);
// IDF1 = 2·IDTP / (Σ truths + Σ hypotheses). A tracker that swaps or fragments ids keeps its
// MOTA nearly but loses IDF1: it says more about identity.
//
// Distances: ground positions in metres (threshold max_distance_m), boxes by 1 − IoU
// (for_boxes(min_iou): a pair matches when IoU > min_iou).

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include <cstdint>
#include <map>
#include <span>
#include <utility>
#include <vector>

#include "services/surveillance_tracker/core/assignment.hpp"

namespace argus::surveillance {

struct MotObject {
  uint64_t id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
};

struct MotBox {
  uint64_t id = 0;
  cv::Rect2d box_px;
};

struct MotSummary {
  uint64_t frames = 0;
  uint64_t truths = 0;           ///< Σ g_t
  uint64_t hypotheses = 0;       ///< Σ h_t
  uint64_t matches = 0;          ///< Σ c_t (true positives)
  uint64_t misses = 0;           ///< Σ m_t (false negatives)
  uint64_t false_positives = 0;  ///< Σ fp_t
  uint64_t id_switches = 0;      ///< Σ mme_t
  uint64_t truth_ids = 0;        ///< distinct truth ids seen
  uint64_t hypothesis_ids = 0;   ///< distinct hypothesis ids seen
  double mota = 0.0;             ///< 1 − (m + fp + mme) / g; 0 frames or no truth: 0
  double motp = 0.0;             ///< mean match distance: [m] on the ground, 1 − IoU for boxes
                                 ///< (MOTChallenge reports the mean IoU, 1 − this)
  double precision = 0.0;        ///< matches / (matches + fp)
  double recall = 0.0;           ///< matches / truths
  uint64_t idtp = 0;             ///< frames matched under the global one-to-one id assignment
  double idf1 = 0.0;             ///< 2·IDTP / (Σ truths + Σ hypotheses)
  double idp = 0.0;              ///< IDTP / Σ hypotheses
  double idr = 0.0;              ///< IDTP / Σ truths
  /// Id switches per 100 true tracks (truth ids), the normalisation.
  [[nodiscard]] double id_switches_per_100_tracks() const {
    return truth_ids > 0 ? 100.0 * static_cast<double>(id_switches) / static_cast<double>(truth_ids) : 0.0;
  }
};

/// Several sequences scored as one set (clips of an evaluation set): their counts summed,
/// IDTP summed (each sequence has its own identities), the rates derived from the sums.
[[nodiscard]] MotSummary combined(std::span<const MotSummary> parts);

/// Intersection over union of two boxes; 0 when either is empty.
[[nodiscard]] double iou(const cv::Rect2d& a, const cv::Rect2d& b);

class MotAccumulator {
 public:
  /// Ground positions: `max_distance_m` > 0, a truth and a hypothesis this far apart or
  /// farther never match. Throws argus::Error (usage) otherwise.
  explicit MotAccumulator(double max_distance_m);
  /// Image boxes: a pair matches when IoU > `min_iou` (0 <= min_iou < 1; MOTChallenge scores
  /// at 0.5; argus' evaluation uses 0.3, the issue's, lenient on box size). Throws on a value
  /// out of range.
  [[nodiscard]] static MotAccumulator for_boxes(double min_iou);

  /// Adds one frame of ground positions. Ids must be unique within each list.
  void add_frame(std::span<const MotObject> truths, std::span<const MotObject> hypotheses);
  /// Adds one frame of boxes (accumulator made by for_boxes()).
  void add_frame(std::span<const MotBox> truths, std::span<const MotBox> hypotheses);
  /// The general form: `distance` is truths x hypotheses, row-major, in the accumulator's
  /// units; a value >= the threshold (or NaN) never matches.
  void add_frame(std::span<const uint64_t> truth_ids, std::span<const uint64_t> hypothesis_ids,
                 std::span<const double> distance);

  [[nodiscard]] MotSummary summary() const;
  /// Id switches of this frame (after the last add_frame), for logs.
  [[nodiscard]] uint64_t last_frame_id_switches() const { return last_switches_; }

 private:
  double max_distance_;
  std::map<uint64_t, uint64_t> previous_;   // truth id -> hypothesis id, last frame
  std::map<uint64_t, uint64_t> last_ever_;  // truth id -> hypothesis id, last match ever
  std::map<std::pair<uint64_t, uint64_t>, uint64_t> pair_frames_;  // (truth, hyp) -> frames within threshold
  std::map<uint64_t, uint64_t> truth_frames_, hyp_frames_;         // id -> frames present
  MotSummary sum_;
  double distance_sum_ = 0.0;
  uint64_t last_switches_ = 0;
  AssignmentSolver solver_;
  std::vector<double> cost_;
  std::vector<int> assignment_;
};

}  // namespace argus::surveillance
