#include "services/surveillance_tracker/core/mot_metrics.hpp"

#include <cmath>
#include <limits>

#include "common/core/error.hpp"

namespace argus::surveillance {

MotAccumulator::MotAccumulator(double max_distance_m) : max_distance_m_(max_distance_m) {
  if (!(max_distance_m > 0.0) || !std::isfinite(max_distance_m)) {
    throw usage_error("MOT metrics: max_distance_m must be finite and > 0");
  }
}

void MotAccumulator::add_frame(std::span<const MotObject> truths, std::span<const MotObject> hypotheses) {
  const std::size_t nt = truths.size(), nh = hypotheses.size();
  std::vector<int> truth_to_hyp(nt, -1);
  std::vector<char> hyp_taken(nh, 0);
  std::map<uint64_t, uint64_t> current;
  double frame_distance = 0.0;
  uint64_t switches = 0;

  // 1. Keep last frame's correspondences that are still valid.
  for (std::size_t i = 0; i < nt; ++i) {
    const auto prev = previous_.find(truths[i].id);
    if (prev == previous_.end()) continue;
    for (std::size_t j = 0; j < nh; ++j) {
      if (hyp_taken[j] || hypotheses[j].id != prev->second) continue;
      const double d = (truths[i].position_m - hypotheses[j].position_m).norm();
      if (d < max_distance_m_) {
        truth_to_hyp[i] = static_cast<int>(j);
        hyp_taken[j] = 1;
        frame_distance += d;
      }
      break;
    }
  }
  // 2. Minimum-cost assignment of the rest.
  cost_.assign(nt * nh, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < nt; ++i) {
    if (truth_to_hyp[i] >= 0) continue;
    for (std::size_t j = 0; j < nh; ++j) {
      if (hyp_taken[j]) continue;
      const double d = (truths[i].position_m - hypotheses[j].position_m).norm();
      if (d < max_distance_m_) cost_[i * nh + j] = d;
    }
  }
  solver_.solve(cost_, static_cast<int>(nt), static_cast<int>(nh), assignment_);
  for (std::size_t i = 0; i < nt; ++i) {
    const int j = assignment_[i];
    if (truth_to_hyp[i] >= 0 || j < 0) continue;
    const auto ju = static_cast<std::size_t>(j);
    truth_to_hyp[i] = j;
    hyp_taken[ju] = 1;
    frame_distance += cost_[i * nh + ju];
    // 3. A new correspondence to another hypothesis than the last one: a mismatch.
    const auto last = last_ever_.find(truths[i].id);
    if (last != last_ever_.end() && last->second != hypotheses[ju].id) ++switches;
  }
  // 4. Counts.
  uint64_t matches = 0;
  for (std::size_t i = 0; i < nt; ++i) {
    if (truth_to_hyp[i] < 0) continue;
    ++matches;
    const uint64_t h = hypotheses[static_cast<std::size_t>(truth_to_hyp[i])].id;
    current[truths[i].id] = h;
    last_ever_[truths[i].id] = h;
  }
  previous_ = std::move(current);
  ++sum_.frames;
  sum_.truths += nt;
  sum_.matches += matches;
  sum_.misses += nt - matches;
  sum_.false_positives += nh - matches;
  sum_.id_switches += switches;
  distance_sum_m_ += frame_distance;
  last_switches_ = switches;
}

MotSummary MotAccumulator::summary() const {
  MotSummary s = sum_;
  if (s.truths > 0) {
    const auto errors = static_cast<double>(s.misses + s.false_positives + s.id_switches);
    s.mota = 1.0 - errors / static_cast<double>(s.truths);
    s.recall = static_cast<double>(s.matches) / static_cast<double>(s.truths);
  }
  if (s.matches + s.false_positives > 0) {
    s.precision = static_cast<double>(s.matches) / static_cast<double>(s.matches + s.false_positives);
  }
  if (s.matches > 0) s.motp_m = distance_sum_m_ / static_cast<double>(s.matches);
  return s;
}

}  // namespace argus::surveillance
