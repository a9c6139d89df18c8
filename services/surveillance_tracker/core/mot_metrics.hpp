#pragma once
// CLEAR MOT metrics (Bernardin & Stiefelhagen, "Evaluating Multiple Object Tracking
// Performance: The CLEAR MOT Metrics", 2008) on the ground plane. Per frame:
//  1. a correspondence (truth o, hypothesis h) of the previous frame is kept if both are
//     still there and closer than the threshold;
//  2. the remaining truths and hypotheses are matched by a minimum-cost assignment on their
//     distance, pairs farther than the threshold forbidden (assignment.hpp);
//  3. a new match of o to a hypothesis other than the one it was last matched to (in any
//     earlier frame) is an id switch (mismatch);
//  4. unmatched truths are misses, unmatched hypotheses false positives.
// MOTA = 1 − Σ(misses + false positives + id switches) / Σ truths;
// MOTP = Σ distance of matches / Σ matches [m].

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "services/surveillance_tracker/core/assignment.hpp"

namespace argus::surveillance {

struct MotObject {
  uint64_t id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
};

struct MotSummary {
  uint64_t frames = 0;
  uint64_t truths = 0;           ///< Σ g_t
  uint64_t matches = 0;          ///< Σ c_t (true positives)
  uint64_t misses = 0;           ///< Σ m_t (false negatives)
  uint64_t false_positives = 0;  ///< Σ fp_t
  uint64_t id_switches = 0;      ///< Σ mme_t
  double mota = 0.0;             ///< 1 − (m + fp + mme) / g; 0 frames or no truth: 0
  double motp_m = 0.0;           ///< mean match distance [m]
  double precision = 0.0;        ///< matches / (matches + fp)
  double recall = 0.0;           ///< matches / truths
};

class MotAccumulator {
 public:
  /// `max_distance_m` > 0: a truth and a hypothesis farther apart never match.
  /// Throws argus::Error (usage) otherwise.
  explicit MotAccumulator(double max_distance_m);

  /// Adds one frame. Ids must be unique within each list.
  void add_frame(std::span<const MotObject> truths, std::span<const MotObject> hypotheses);

  [[nodiscard]] MotSummary summary() const;
  /// Id switches of this frame (after the last add_frame), for logs.
  [[nodiscard]] uint64_t last_frame_id_switches() const { return last_switches_; }

 private:
  double max_distance_m_;
  std::map<uint64_t, uint64_t> previous_;   // truth id -> hypothesis id, last frame
  std::map<uint64_t, uint64_t> last_ever_;  // truth id -> hypothesis id, last match ever
  MotSummary sum_;
  double distance_sum_m_ = 0.0;
  uint64_t last_switches_ = 0;
  AssignmentSolver solver_;
  std::vector<double> cost_;
  std::vector<int> assignment_;
};

}  // namespace argus::surveillance
