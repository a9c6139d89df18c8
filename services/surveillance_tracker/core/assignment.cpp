#include "services/surveillance_tracker/core/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "common/core/error.hpp"

namespace argus::surveillance {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
std::size_t idx(int i) { return static_cast<std::size_t>(i); }
}  // namespace

void AssignmentSolver::solve(std::span<const double> cost, int rows, int cols, std::vector<int>& row_to_col) {
  if (rows < 0 || cols < 0 || cost.size() != idx(rows) * idx(cols)) {
    throw usage_error("assignment: cost matrix size does not match rows x cols");
  }
  row_to_col.assign(idx(rows), -1);
  if (rows == 0 || cols == 0) return;

  // The method below needs n <= m: transpose a tall matrix.
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows;
  const int m = transpose ? rows : cols;
  double max_finite = 0.0;
  for (const double c : cost) {
    if (std::isfinite(c)) {
      if (c < 0.0) throw usage_error("assignment: negative cost");
      if (c > max_finite) max_finite = c;
    }
  }
  // Big M: more than any sum of n feasible costs, so one more feasible pair always wins.
  const double big = (max_finite + 1.0) * (static_cast<double>(n) + 1.0);
  const std::size_t stride = idx(m) + 1;
  a_.resize((idx(n) + 1) * stride);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double c = transpose ? cost[idx(j) * idx(cols) + idx(i)] : cost[idx(i) * idx(cols) + idx(j)];
      a_[idx(i + 1) * stride + idx(j + 1)] = std::isfinite(c) ? c : big;
    }
  }
  u_.assign(idx(n) + 1, 0.0);
  v_.assign(idx(m) + 1, 0.0);
  p_.assign(idx(m) + 1, 0);  // p_[j]: row matched to column j (1-based), 0 = free
  way_.assign(idx(m) + 1, 0);
  minv_.resize(idx(m) + 1);
  used_.resize(idx(m) + 1);
  for (int i = 1; i <= n; ++i) {
    // Shortest augmenting path from row i (Dijkstra on reduced costs), column 0 virtual.
    p_[0] = i;
    int j0 = 0;
    std::fill(minv_.begin(), minv_.end(), kInf);
    std::fill(used_.begin(), used_.end(), 0);
    do {
      used_[idx(j0)] = 1;
      const int i0 = p_[idx(j0)];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used_[idx(j)]) continue;
        const double cur = a_[idx(i0) * stride + idx(j)] - u_[idx(i0)] - v_[idx(j)];
        if (cur < minv_[idx(j)]) {
          minv_[idx(j)] = cur;
          way_[idx(j)] = j0;
        }
        if (minv_[idx(j)] < delta) {
          delta = minv_[idx(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[idx(j)]) {
          u_[idx(p_[idx(j)])] += delta;
          v_[idx(j)] -= delta;
        } else {
          minv_[idx(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p_[idx(j0)] != 0);
    do {  // augment along the path
      const int j1 = way_[idx(j0)];
      p_[idx(j0)] = p_[idx(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= m; ++j) {
    const int i = p_[idx(j)];
    if (i == 0) continue;
    const int r = transpose ? j - 1 : i - 1;
    const int c = transpose ? i - 1 : j - 1;
    if (std::isfinite(cost[idx(r) * idx(cols) + idx(c)])) row_to_col[idx(r)] = c;  // drop gated pairs
  }
}

std::vector<int> solve_assignment(std::span<const double> cost, int rows, int cols) {
  AssignmentSolver solver;
  std::vector<int> out;
  solver.solve(cost, rows, cols, out);
  return out;
}

double assignment_cost(std::span<const double> cost, int cols, const std::vector<int>& row_to_col) {
  double sum = 0.0;
  for (std::size_t r = 0; r < row_to_col.size(); ++r) {
    if (row_to_col[r] >= 0) sum += cost[r * idx(cols) + idx(row_to_col[r])];
  }
  return sum;
}

}  // namespace argus::surveillance
