#pragma once
// Global assignment of detections to tracks: the Hungarian (Kuhn-Munkres) method in its
// O(n²m) shortest-augmenting-path form with row/column potentials (Jonker-Volgenant style),
// on a rectangular cost matrix with forbidden (gated) entries. The issue asks for a global
// assignment, not greedy first-come: with two targets close together, greedy can take one
// target's blob for the other and swap their ids; the global minimum of the summed cost
// does not.
//
// Forbidden entries (+inf or NaN: outside the gate) are replaced by a "big M" larger than the
// sum of any feasible assignment, so the solution first maximises the number of feasible pairs
// and then minimises their total cost; pairs left on a forbidden entry are reported as
// unassigned.

#include <span>
#include <vector>

namespace argus::surveillance {

/// Reusable workspace: no allocation once it has seen the largest problem.
class AssignmentSolver {
 public:
  /// `cost` is rows x cols, row-major; finite entries >= 0 are allowed pairs, +inf/NaN
  /// forbidden. On return row_to_col[r] is the column of row r or -1 (resized to rows).
  /// rows or cols may be 0. Throws argus::Error (usage) if cost.size() != rows * cols or a
  /// finite cost is negative.
  void solve(std::span<const double> cost, int rows, int cols, std::vector<int>& row_to_col);

 private:
  std::vector<double> a_;  // square-or-wide working copy (n <= m), 1-based with padding
  std::vector<double> u_, v_, minv_;
  std::vector<int> p_, way_;
  std::vector<char> used_;
};

/// Convenience: one solve with a fresh workspace.
[[nodiscard]] std::vector<int> solve_assignment(std::span<const double> cost, int rows, int cols);

/// Sum of the costs of the assigned pairs (test helper and for logs).
[[nodiscard]] double assignment_cost(std::span<const double> cost, int cols,
                                     const std::vector<int>& row_to_col);

}  // namespace argus::surveillance
