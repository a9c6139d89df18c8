#include "services/binocular_tracker/core/params.hpp"

namespace argus::gaze {

void validate(const GazeParams& p) {
  validate(p.state);
  validate(p.saccade);
  validate(p.fixation);
  validate(p.target_motion);
  validate(p.pursuit);
  validate(p.auto_focus);
  validate(p.aperture);
  validate(p.cross_check);
}

}  // namespace argus::gaze
