#include "services/surveillance_tracker/core/mot_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/core/error.hpp"

namespace argus::surveillance {

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  if (a.width <= 0 || a.height <= 0 || b.width <= 0 || b.height <= 0) return 0.0;
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

MotAccumulator::MotAccumulator(double max_distance_m) : max_distance_(max_distance_m) {
  if (!(max_distance_m > 0.0) || !std::isfinite(max_distance_m)) {
    throw usage_error("MOT metrics: max_distance_m must be finite and > 0");
  }
}

MotAccumulator MotAccumulator::for_boxes(double min_iou) {
  if (!(min_iou >= 0.0 && min_iou < 1.0)) throw usage_error("MOT metrics: min_iou must be in [0, 1)");
  return MotAccumulator(1.0 - min_iou);
}

namespace {

// Ids and the truths x hypotheses distance matrix of one frame, for the general add_frame.
template <typename T, typename Distance>
void add_objects(MotAccumulator& acc, std::span<const T> truths, std::span<const T> hypotheses, Distance distance) {
  std::vector<uint64_t> t_ids, h_ids;
  std::vector<double> d;
  d.reserve(truths.size() * hypotheses.size());
  for (const auto& t : truths) t_ids.push_back(t.id);
  for (const auto& h : hypotheses) h_ids.push_back(h.id);
  for (const auto& t : truths) {
    for (const auto& h : hypotheses) d.push_back(distance(t, h));
  }
  acc.add_frame(std::span<const uint64_t>(t_ids), std::span<const uint64_t>(h_ids), std::span<const double>(d));
}

// The rates of a summary from its counts and the summed match distance: the one place of the
// formulas, for one sequence (summary) and for a set of them (combined).
void derive_rates(MotSummary& s, double distance_sum) {
  s.mota = s.precision = s.recall = s.motp = s.idf1 = s.idp = s.idr = 0.0;
  if (s.truths > 0) {
    const auto errors = static_cast<double>(s.misses + s.false_positives + s.id_switches);
    s.mota = 1.0 - errors / static_cast<double>(s.truths);
    s.recall = static_cast<double>(s.matches) / static_cast<double>(s.truths);
    s.idr = static_cast<double>(s.idtp) / static_cast<double>(s.truths);
  }
  if (s.matches + s.false_positives > 0) {
    s.precision = static_cast<double>(s.matches) / static_cast<double>(s.matches + s.false_positives);
  }
  if (s.matches > 0) s.motp = distance_sum / static_cast<double>(s.matches);
  if (s.truths + s.hypotheses > 0) {
    s.idf1 = 2.0 * static_cast<double>(s.idtp) / static_cast<double>(s.truths + s.hypotheses);
  }
  if (s.hypotheses > 0) s.idp = static_cast<double>(s.idtp) / static_cast<double>(s.hypotheses);
}

}  // namespace

void MotAccumulator::add_frame(std::span<const MotObject> truths, std::span<const MotObject> hypotheses) {
  add_objects(*this, truths, hypotheses,
              [](const MotObject& t, const MotObject& h) { return (t.position_m - h.position_m).norm(); });
}

void MotAccumulator::add_frame(std::span<const MotBox> truths, std::span<const MotBox> hypotheses) {
  add_objects(*this, truths, hypotheses, [](const MotBox& t, const MotBox& h) { return 1.0 - iou(t.box_px, h.box_px); });
}

void MotAccumulator::add_frame(std::span<const uint64_t> truth_ids, std::span<const uint64_t> hypothesis_ids,
                               std::span<const double> distance) {
  const std::size_t nt = truth_ids.size(), nh = hypothesis_ids.size();
  if (distance.size() != nt * nh) throw usage_error("MOT metrics: distance matrix is not truths x hypotheses");
  const auto within = [&](std::size_t i, std::size_t j) { return distance[i * nh + j] < max_distance_; };
  std::vector<int> truth_to_hyp(nt, -1);
  std::vector<char> hyp_taken(nh, 0);
  std::map<uint64_t, uint64_t> current;
  double frame_distance = 0.0;
  uint64_t switches = 0;

  // 1. Keep last frame's correspondences that are still valid.
  for (std::size_t i = 0; i < nt; ++i) {
    const auto prev = previous_.find(truth_ids[i]);
    if (prev == previous_.end()) continue;
    for (std::size_t j = 0; j < nh; ++j) {
      if (hyp_taken[j] || hypothesis_ids[j] != prev->second) continue;
      if (within(i, j)) {
        truth_to_hyp[i] = static_cast<int>(j);
        hyp_taken[j] = 1;
        frame_distance += distance[i * nh + j];
      }
      break;
    }
  }
  // 2. Minimum-cost assignment of the rest.
  cost_.assign(nt * nh, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < nt; ++i) {
    if (truth_to_hyp[i] >= 0) continue;
    for (std::size_t j = 0; j < nh; ++j) {
      if (!hyp_taken[j] && within(i, j)) cost_[i * nh + j] = distance[i * nh + j];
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
    const auto last = last_ever_.find(truth_ids[i]);
    if (last != last_ever_.end() && last->second != hypothesis_ids[ju]) ++switches;
  }
  // 4. Counts.
  uint64_t matches = 0;
  for (std::size_t i = 0; i < nt; ++i) {
    if (truth_to_hyp[i] < 0) continue;
    ++matches;
    const uint64_t h = hypothesis_ids[static_cast<std::size_t>(truth_to_hyp[i])];
    current[truth_ids[i]] = h;
    last_ever_[truth_ids[i]] = h;
  }
  // Identity bookkeeping: every pair within the threshold, matched this frame or not.
  for (std::size_t i = 0; i < nt; ++i) {
    ++truth_frames_[truth_ids[i]];
    for (std::size_t j = 0; j < nh; ++j) {
      if (within(i, j)) ++pair_frames_[{truth_ids[i], hypothesis_ids[j]}];
    }
  }
  for (std::size_t j = 0; j < nh; ++j) ++hyp_frames_[hypothesis_ids[j]];

  previous_ = std::move(current);
  ++sum_.frames;
  sum_.truths += nt;
  sum_.hypotheses += nh;
  sum_.matches += matches;
  sum_.misses += nt - matches;
  sum_.false_positives += nh - matches;
  sum_.id_switches += switches;
  distance_sum_ += frame_distance;
  last_switches_ = switches;
}

MotSummary MotAccumulator::summary() const {
  MotSummary s = sum_;
  s.truth_ids = truth_frames_.size();
  s.hypothesis_ids = hyp_frames_.size();
  // IDTP: the one-to-one truth id <-> hypothesis id assignment with the most co-matched
  // frames. Maximise Σ count by minimising Σ (max − count) over a matrix with every entry
  // finite: a pair never within the threshold costs max (it adds nothing). Forbidding those
  // pairs instead would make the solver maximise the NUMBER of pairs first (its big-M rule)
  // and miss the best total.
  std::map<uint64_t, int> row, col;
  for (const auto& [id, n] : truth_frames_) row.emplace(id, static_cast<int>(row.size()));
  for (const auto& [id, n] : hyp_frames_) col.emplace(id, static_cast<int>(col.size()));
  uint64_t most = 0;
  for (const auto& [pair, n] : pair_frames_) most = std::max(most, n);
  const int rows = static_cast<int>(row.size()), cols = static_cast<int>(col.size());
  if (most > 0 && rows > 0 && cols > 0) {
    std::vector<double> cost(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols),
                             static_cast<double>(most));
    for (const auto& [pair, n] : pair_frames_) {
      const auto r = static_cast<std::size_t>(row.at(pair.first)), c = static_cast<std::size_t>(col.at(pair.second));
      cost[r * static_cast<std::size_t>(cols) + c] = static_cast<double>(most - n);
    }
    const std::vector<int> match = solve_assignment(cost, rows, cols);
    std::vector<uint64_t> truth_by_row(static_cast<std::size_t>(rows)), hyp_by_col(static_cast<std::size_t>(cols));
    for (const auto& [id, r] : row) truth_by_row[static_cast<std::size_t>(r)] = id;
    for (const auto& [id, c] : col) hyp_by_col[static_cast<std::size_t>(c)] = id;
    for (int r = 0; r < rows; ++r) {
      const int c = match[static_cast<std::size_t>(r)];
      if (c < 0) continue;
      const auto it = pair_frames_.find({truth_by_row[static_cast<std::size_t>(r)], hyp_by_col[static_cast<std::size_t>(c)]});
      if (it != pair_frames_.end()) s.idtp += it->second;
    }
  }
  derive_rates(s, distance_sum_);
  return s;
}

MotSummary combined(std::span<const MotSummary> parts) {
  MotSummary s;
  double distance_sum = 0.0;
  for (const MotSummary& p : parts) {
    s.frames += p.frames;
    s.truths += p.truths;
    s.hypotheses += p.hypotheses;
    s.matches += p.matches;
    s.misses += p.misses;
    s.false_positives += p.false_positives;
    s.id_switches += p.id_switches;
    s.truth_ids += p.truth_ids;
    s.hypothesis_ids += p.hypothesis_ids;
    s.idtp += p.idtp;
    distance_sum += p.motp * static_cast<double>(p.matches);
  }
  derive_rates(s, distance_sum);
  return s;
}

}  // namespace argus::surveillance
