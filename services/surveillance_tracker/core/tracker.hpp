#pragma once
// Multi-target tracker of seed 001 §2.1: "An α-β filter is associated to each blob detected in
// the difference image." Per frame: predict every track (constant velocity), build the gated
// cost matrix track x blob (distance [px] from the predicted centroid), assign globally
// (Hungarian, assignment.hpp), correct the assigned tracks, coast the others, start tentative
// tracks on the blobs left over, and run the life cycle
//   tentative --confirm_hits hits--> confirmed --lost_after_misses misses--> lost
//   lost --a blob again--> confirmed (same id);  --delete_after_misses misses--> deleted
//   tentative --tentative_max_misses misses--> deleted.
// Before the assignment (issue 23), fragments inside one confirmed track's predicted box are
// joined into one measurement, and a blob holding two confirmed tracks' predictions is an
// occlusion group that holds them (predicted, no miss) until it parts. A tentative track is
// confirmed only once its blobs changed (TrackerParams::confirm_motion_hits): no track from
// a ghost.
// Ids are monotonic from 1 and never reused. Each track also carries a second α-β filter on
// its ground position (the blob's foot point through the homography) for ground velocity.

#include <array>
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

/// The detector's foreground mask the blobs come from (CV_8UC1, non-zero = foreground), and
/// the input pixels per mask pixel: what splits an occlusion group among its tracks.
/// `grey`: the frame the mask was made from, at the mask's size (CV_8UC1): the tracks'
/// appearance (grey-level histograms of their foreground pixels).
struct Foreground {
  const cv::Mat* mask = nullptr;
  double scale = 1.0;
  const cv::Mat* grey = nullptr;
};

class MultiTargetTracker {
 public:
  /// `ground` may be null (no ground plane). Throws argus::Error (usage) on bad params.
  MultiTargetTracker(const TrackerParams& params, const estimation::GroundPlaneMap* ground);

  /// One frame of blobs at `stamp_ns`. Writes all live tracks, in id order, to `tracks`.
  /// A stamp not after the previous one is taken as dt = 0 (no motion predicted) and counted.
  /// Without `foreground`, tracks in an occlusion group are predicted inside it.
  void update(std::span<const vision::Blob> blobs, int64_t stamp_ns, std::vector<Track>& tracks,
              Counters& counters, const Foreground& foreground = {});

 private:
  static constexpr int kAppearanceBins = 16;
  using Appearance = std::array<float, kAppearanceBins>;
  struct Slot {
    Track track;
    estimation::AlphaBetaFilter image;
    estimation::AlphaBetaFilter ground;
    Eigen::Vector2d bottom_offset_px = Eigen::Vector2d::Zero();  // bottom − centroid of the last blob
    Eigen::Vector2d box_offset_px = Eigen::Vector2d::Zero();     // box corner − centroid
    Appearance appearance{};
    bool has_appearance = false;
  };
  // What the assignment sees: a blob, or a confirmed track's fragments joined, or a group.
  struct Measurement {
    vision::Blob blob;
    int blob_index = -1;     // the first part's index in the frame's blobs
    std::vector<int> parts;  // indices of the blobs it is made of
    bool group = false;
    Appearance appearance{};
    bool has_appearance = false;
  };
  void correct(Slot& s, const vision::Blob& blob, int blob_index, double dt_s);
  void coast(Slot& s, double dt_s);
  void update_ground(Slot& s, double dt_s, bool measured);
  void advance_state(Slot& s, Counters& counters) const;
  [[nodiscard]] bool is_fragment(const vision::Blob& blob) const;
  static bool histogram(const cv::Rect2d& box, const Foreground& fg, Appearance& out);
  static double bhattacharyya(const Appearance& a, const Appearance& b);
  static void learn_appearance(Slot& s, const Appearance& a);
  void find_groups(std::span<const vision::Blob> blobs);
  void merge_fragments(std::span<const vision::Blob> blobs);
  [[nodiscard]] bool split_from_group(int i, const cv::Rect2d& group, const Foreground& fg, vision::Blob& part) const;
  void hold_in_group(Slot& s, const cv::Rect2d& group, double dt_s);

  TrackerParams params_;
  const estimation::GroundPlaneMap* ground_;
  std::vector<Slot> slots_;
  uint64_t next_id_ = 1;
  std::optional<int64_t> last_stamp_ns_;
  AssignmentSolver solver_;
  std::vector<double> cost_;
  std::vector<int> track_to_blob_;
  std::vector<char> blob_used_;
  std::vector<Eigen::Vector2d> predicted_;
  std::vector<cv::Rect2d> predicted_box_;
  std::vector<char> group_blob_;
  std::vector<int> group_of_track_;
  std::vector<int> members_;
  std::vector<int> claim_;
  std::vector<Measurement> measurements_;
};

}  // namespace argus::surveillance
