#pragma once
// argus-gaze's config (common/config/proto/binocular_tracker.proto) as the core's setup: the
// one mapping, shared by the node and the tests. No DDS here.

#include "binocular_tracker.pb.h"
#include "common/config/loader.hpp"
#include "services/binocular_tracker/core/gaze_tracker.hpp"

namespace argus::gaze {

/// The head geometry of the config (the same construction as argus-dynamics' Head: base at
/// (x, y, z) turned by yaw about the world z, the TRICLOPS baseline, the joint offsets).
[[nodiscard]] kinematics::PanTiltHeadGeometry head_geometry_of(const config::BinocularTrackerConfig& cfg);

/// The tracker's setup from the config, field for field; the lens model fitted from the
/// calibration table (or the ideal lens's). Throws argus::Error (usage) when the table does
/// not determine the polynomial (check_config reports it with its location first).
[[nodiscard]] GazeTrackerSetup setup_of(const config::BinocularTrackerConfig& cfg);

/// The consistency checks the generic range checks cannot express, each reported through
/// `loaded` (file, line and field): the frame period a whole number of command periods,
/// hysteresis thresholds in order, the refresh score above the minimum score, the aperture and
/// focus ranges in order, a calibration table that determines the polynomial, distinct
/// non-empty topics; then the core's own validation. Throws argus::Error (usage).
void check_config(const config::BinocularTrackerConfig& cfg, const config::LoadedConfig& loaded);

}  // namespace argus::gaze
