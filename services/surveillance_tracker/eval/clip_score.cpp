#include "services/surveillance_tracker/eval/clip_score.hpp"

#include <algorithm>
#include <limits>

#include "services/surveillance_tracker/core/assignment.hpp"

namespace argus::surveillance::eval {

void score_frame(MotAccumulator& acc, const std::vector<TruthBox>& truth, const std::vector<MotBox>& hypotheses,
                 double min_visible) {
  // One-to-one match of the hypotheses to ALL truths (IoU > kMinIou, the largest IoU sum);
  // a hypothesis matched to a person who is not required is left out of the frame; every
  // other one is scored against the required truths.
  const int nt = static_cast<int>(truth.size()), nh = static_cast<int>(hypotheses.size());
  std::vector<double> cost(static_cast<std::size_t>(nt) * static_cast<std::size_t>(nh),
                           std::numeric_limits<double>::infinity());
  for (int i = 0; i < nt; ++i) {
    for (int j = 0; j < nh; ++j) {
      const double v = iou(truth[static_cast<std::size_t>(i)].box_px, hypotheses[static_cast<std::size_t>(j)].box_px);
      if (v > kMinIou) cost[static_cast<std::size_t>(i * nh + j)] = 1.0 - v;
    }
  }
  const std::vector<int> match = solve_assignment(cost, nt, nh);
  std::vector<char> left_out(static_cast<std::size_t>(nh), 0);
  std::vector<MotBox> required, kept;
  for (int i = 0; i < nt; ++i) {
    const TruthBox& t = truth[static_cast<std::size_t>(i)];
    if (t.visible >= min_visible) {
      required.push_back({t.id, t.box_px});
    } else if (match[static_cast<std::size_t>(i)] >= 0) {
      left_out[static_cast<std::size_t>(match[static_cast<std::size_t>(i)])] = 1;
    }
  }
  for (int j = 0; j < nh; ++j) {
    if (!left_out[static_cast<std::size_t>(j)]) kept.push_back(hypotheses[static_cast<std::size_t>(j)]);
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
