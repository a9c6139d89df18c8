#include "services/surveillance_tracker/eval/clip_score.hpp"

#include <algorithm>

namespace argus::surveillance::eval {

void score_frame(MotAccumulator& acc, const std::vector<TruthBox>& truth, const std::vector<MotBox>& hypotheses,
                 double min_visible) {
  std::vector<MotBox> required, optional, kept;
  for (const TruthBox& t : truth) (t.visible >= min_visible ? required : optional).push_back({t.id, t.box_px});
  // A hypothesis that overlaps a person who is not required more than any required one is
  // left out of the frame (neither a match nor a false positive).
  for (const MotBox& h : hypotheses) {
    double best_required = 0.0, best_optional = 0.0;
    for (const MotBox& t : required) best_required = std::max(best_required, iou(t.box_px, h.box_px));
    for (const MotBox& t : optional) best_optional = std::max(best_optional, iou(t.box_px, h.box_px));
    if (best_optional > kMinIou && best_optional > best_required) continue;
    kept.push_back(h);
  }
  acc.add_frame(std::span<const MotBox>(required), std::span<const MotBox>(kept));
}

std::vector<MotBox> confirmed_boxes(const std::vector<Track>& tracks) {
  std::vector<MotBox> out;
  for (const Track& t : tracks) {
    if (t.state == TrackState::kConfirmed) out.push_back({t.id, t.box_px});
  }
  return out;
}

}  // namespace argus::surveillance::eval
