#pragma once
// All parameters of the binocular tracker core (seed 001 §2.2-2.4, §3), one struct per part.
// The service config (argus-gaze, later) maps its proto fields one to one onto these. Each
// field says its unit, its default and where the default comes from (the seed, or "chosen"
// with the reason where the seed gives no number).

#include "services/binocular_tracker/core/cross_check.hpp"
#include "services/binocular_tracker/core/fixation.hpp"
#include "services/binocular_tracker/core/gaze_state.hpp"
#include "services/binocular_tracker/core/lens.hpp"
#include "services/binocular_tracker/core/pursuit.hpp"
#include "services/binocular_tracker/core/saccade.hpp"

namespace argus::gaze {

struct GazeParams {
  GazeStateParams state;
  SaccadeParams saccade;
  FixationParams fixation;
  TargetMotionParams target_motion;
  PursuitParams pursuit;          ///< includes the vergence params
  AutoFocusParams auto_focus;
  ApertureClimberParams aperture;
  CrossCheckParams cross_check;
};

/// Throws argus::Error (usage) naming the first field out of range.
void validate(const GazeParams& p);

}  // namespace argus::gaze
