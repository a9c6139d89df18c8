#pragma once
// A recorded surveillance run read into the report's GazeLog: every GazeStatus joined with the
// head state and the left eye's camera_info of its stamp (exact-stamp join, DESIGN.md §3), and
// the intrusions of the zone events. Used by `argus report gaze` and `argus experiment gaze`.

#include <cstdint>
#include <string>
#include <vector>

#include "common/dds/topics.hpp"
#include "services/binocular_tracker/report/gaze_report.hpp"

namespace argus::gaze::report {

struct GazeTopics {
  std::string status = topics::kGazeStatus;
  std::string head = topics::kHeadState;
  std::string command = topics::kHeadCommand;
  std::string zone_event = topics::kSurveillanceZoneEvent;
  std::string left_info = "head/left/camera_info";
};

struct GazeReadCounts {
  uint64_t statuses = 0;     ///< distinct GazeStatus stamps
  uint64_t undecodable = 0;  ///< messages of those topics that did not decode (skipped)
  std::vector<std::string> problems;  ///< what the MCAP scan skipped (damaged chunks ...)
};

/// Reads `path` (MCAP). Throws argus::Error when the file cannot be opened at all.
[[nodiscard]] GazeLog read_gaze_recording(const std::string& path, const GazeTopics& topics, GazeReadCounts& counts);

}  // namespace argus::gaze::report
