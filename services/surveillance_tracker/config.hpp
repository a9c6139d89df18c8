#pragma once
// argus-surveillance's config (common/config/proto/surveillance_tracker.proto) as the core's
// parameters: the one mapping, shared by the node and `argus report tracks` (which draws the
// critical areas through the same ground plane). No DDS here.

#include "common/config/loader.hpp"
#include "services/surveillance_tracker/core/params.hpp"
#include "surveillance_tracker.pb.h"

namespace argus::surveillance {

/// The core's parameters from the config, field for field. No checks beyond the proto's own.
[[nodiscard]] SurveillanceParams params_of(const config::SurveillanceTrackerConfig& cfg);

/// The consistency checks the generic range checks cannot express, each reported through
/// `loaded` (file, line and field): odd morphology sizes, miss counts in order, 0 or >= 4
/// ground pairs that give a homography, areas of >= 3 vertices with unique ids and short names,
/// areas only with a ground plane, distinct non-empty topics. Throws argus::Error (usage).
void check_config(const config::SurveillanceTrackerConfig& cfg, const config::LoadedConfig& loaded);

}  // namespace argus::surveillance
