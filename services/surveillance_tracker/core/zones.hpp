#pragma once
// Critical areas of seed 001 §2.1 ("intrusion (in the critical area) is easily detected by
// checking the position of each blob/target"). The seed maps the area's boundary into the
// image; we test the track's ground position against the polygon on the ground instead (the
// same test through the homography, and the position already carries the seed's foot-point
// compensation). Inertia: an intrusion is raised after `inertia_frames` consecutive frames
// inside, an exit after as many outside, so a track flickering across the boundary raises one
// intrusion, not one per frame.

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

#include "services/surveillance_tracker/core/params.hpp"
#include "services/surveillance_tracker/core/types.hpp"

namespace argus::surveillance {

/// Even-odd (crossing number) test; points on an edge may go either way. A polygon of fewer
/// than 3 vertices contains nothing.
[[nodiscard]] bool point_in_polygon(const Eigen::Vector2d& p, std::span<const Eigen::Vector2d> polygon);

class ZoneMonitor {
 public:
  /// Throws argus::Error (usage) on an area of fewer than 3 vertices, a non-finite vertex,
  /// duplicate area ids or inertia_frames < 1.
  explicit ZoneMonitor(const ZoneParams& params);

  /// Confirmed tracks with a ground position are tested; tentative and lost tracks keep their
  /// counters (a lost track is not seen, neither inside nor outside). A track that is gone
  /// from `tracks` while inside an area raises an exit with track_deleted. Appends to `events`.
  void update(std::span<const Track> tracks, int64_t stamp_ns, std::vector<ZoneEvent>& events);

  /// True if the track is currently flagged inside the area (after inertia).
  [[nodiscard]] bool inside(uint64_t track_id, uint32_t area_id) const;

 private:
  struct Entry {
    uint64_t track_id = 0;
    std::size_t area = 0;  // index into params_.areas
    bool inside = false;
    int inside_run = 0;    // consecutive frames tested inside
    int outside_run = 0;   // consecutive frames tested outside
    Eigen::Vector2d last_ground_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d last_velocity_mps = Eigen::Vector2d::Zero();
    bool seen = false;     // its track is in this frame's list
  };
  Entry& entry(uint64_t track_id, std::size_t area);

  ZoneParams params_;
  std::vector<Entry> entries_;
};

}  // namespace argus::surveillance
