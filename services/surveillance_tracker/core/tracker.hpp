#pragma once
// Multi-target tracker of seed 001 §2.1: "An α-β filter is associated to each blob detected in
// the difference image." Per frame: predict every track (constant velocity), build the gated
// cost matrix track x blob (distance [px] from the predicted centroid), assign globally
// (Hungarian, assignment.hpp), correct the assigned tracks, coast the others, start tentative
// tracks on the blobs left over, and run the life cycle
//   tentative --confirm_hits hits--> confirmed --lost_after_misses misses--> lost
//   lost --a blob again--> confirmed (same id);  --delete_after_misses misses--> deleted
//   tentative --tentative_max_misses misses--> deleted.
// Ids are monotonic from 1 and never reused. Each track also carries a second α-β filter on
// its ground position (the blob's foot point through the homography) for ground velocity.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "common/estimation/alpha_beta.hpp"
#include "common/estimation/homography.hpp"
#include "common/vision/blobs.hpp"
#include "services/surveillance_tracker/core/assignment.hpp"
#include "services/surveillance_tracker/core/params.hpp"
#include "services/surveillance_tracker/core/types.hpp"

namespace argus::surveillance {

class MultiTargetTracker {
 public:
  /// `ground` may be null (no ground plane). Throws argus::Error (usage) on bad params.
  MultiTargetTracker(const TrackerParams& params, const estimation::GroundPlaneMap* ground);

  /// One frame of blobs at `stamp_ns`. Writes all live tracks, in id order, to `tracks`.
  /// A stamp not after the previous one is taken as dt = 0 (no motion predicted) and counted.
  void update(std::span<const vision::Blob> blobs, int64_t stamp_ns, std::vector<Track>& tracks,
              Counters& counters);

 private:
  struct Slot {
    Track track;
    estimation::AlphaBetaFilter image;
    estimation::AlphaBetaFilter ground;
    Eigen::Vector2d bottom_offset_px = Eigen::Vector2d::Zero();  // bottom − centroid of the last blob
    Eigen::Vector2d box_offset_px = Eigen::Vector2d::Zero();     // box corner − centroid
  };
  void correct(Slot& s, const vision::Blob& blob, int blob_index, double dt_s);
  void coast(Slot& s, double dt_s);
  void update_ground(Slot& s, double dt_s, bool measured);
  void advance_state(Slot& s, Counters& counters) const;
  [[nodiscard]] bool is_fragment(const vision::Blob& blob) const;

  TrackerParams params_;
  const estimation::GroundPlaneMap* ground_;
  std::vector<Slot> slots_;
  uint64_t next_id_ = 1;
  std::optional<int64_t> last_stamp_ns_;
  AssignmentSolver solver_;
  std::vector<double> cost_;
  std::vector<int> track_to_blob_;
  std::vector<char> blob_used_;
};

}  // namespace argus::surveillance
