#pragma once
// Scoring a tracker's boxes against the truth of synthetic_video.hpp (issue 23), the same way
// for argus-surveillance and the baseline: CLEAR-MOT and IDF1 with IoU > 0.3 (mot_metrics.hpp).
// A person less than `min_visible` visible (hidden behind another, mostly outside the image)
// is not required ("don't care", as in MOTChallenge): the hypotheses are first matched one to
// one against all truths, and the one matched to such a person is neither a match nor a false
// positive; it is no miss either. argus is scored on its confirmed tracks, coasting ones
// included (what it publishes); the baseline on the tracks it confirms in the frame.

#include <vector>

#include "services/surveillance_tracker/core/mot_metrics.hpp"
#include "services/surveillance_tracker/core/types.hpp"
#include "services/surveillance_tracker/eval/synthetic_video.hpp"

namespace argus::surveillance::eval {

inline constexpr double kMinIou = 0.3;
inline constexpr double kMinVisible = 0.5;

/// Adds one frame to `acc` (made by MotAccumulator::for_boxes(kMinIou)).
void score_frame(MotAccumulator& acc, const std::vector<TruthBox>& truth, const std::vector<MotBox>& hypotheses,
                 double min_visible = kMinVisible);

/// The hypotheses of argus-surveillance: its confirmed tracks (coasting ones included).
[[nodiscard]] std::vector<MotBox> confirmed_boxes(const std::vector<Track>& tracks);

}  // namespace argus::surveillance::eval
