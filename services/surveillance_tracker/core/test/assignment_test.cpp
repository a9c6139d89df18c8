// GIVEN a gated cost matrix WHEN solved THEN the assignment is the global optimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "common/core/error.hpp"
#include "services/surveillance_tracker/core/assignment.hpp"

namespace argus::surveillance {
namespace {

constexpr double kX = std::numeric_limits<double>::infinity();

// Brute force over all injective maps of rows to columns-or-nothing: maximum number of
// feasible pairs first, then minimum cost (what big M encodes).
std::pair<int, double> brute_force(const std::vector<double>& c, int rows, int cols) {
  std::pair<int, double> best{-1, 0.0};
  std::vector<int> pick(static_cast<std::size_t>(rows), -1);
  std::vector<char> used(static_cast<std::size_t>(cols), 0);
  auto rec = [&](auto&& self, int r, int n, double sum) -> void {
    if (r == rows) {
      if (n > best.first || (n == best.first && sum < best.second - 1e-12)) best = {n, sum};
      return;
    }
    self(self, r + 1, n, sum);  // row r unassigned
    for (int j = 0; j < cols; ++j) {
      const double v = c[static_cast<std::size_t>(r * cols + j)];
      if (used[static_cast<std::size_t>(j)] || v == kX) continue;
      used[static_cast<std::size_t>(j)] = 1;
      self(self, r + 1, n + 1, sum + v);
      used[static_cast<std::size_t>(j)] = 0;
    }
  };
  rec(rec, 0, 0, 0.0);
  return best;
}

TEST(Assignment, EmptyMatricesGiveNoPairs) {
  EXPECT_TRUE(solve_assignment({}, 0, 0).empty());
  EXPECT_EQ(solve_assignment({}, 3, 0), (std::vector<int>{-1, -1, -1}));
  EXPECT_TRUE(solve_assignment({}, 0, 4).empty());
}

TEST(Assignment, GlobalOptimumWhereGreedyFails) {
  // Greedy takes the cheapest pair (row 0, col 0: 1) and then pays 10 for row 1; the optimum
  // is 2 + 2.
  const std::vector<double> c = {1, 2,
                                 2, 10};
  const auto a = solve_assignment(c, 2, 2);
  EXPECT_EQ(a, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(assignment_cost(c, 2, a), 4.0);
}

TEST(Assignment, GatedPairsAreNeverAssigned) {
  const std::vector<double> c = {kX, 3,
                                 kX, 1};
  const auto a = solve_assignment(c, 2, 2);
  EXPECT_EQ(a[0], -1);
  EXPECT_EQ(a[1], 1);
}

TEST(Assignment, MoreFeasiblePairsBeatALowerCost) {
  // Row 0 could take col 0 for 0.1, but then row 1 (only col 0 feasible) gets nothing.
  const std::vector<double> c = {0.1, 5,
                                 1, kX};
  EXPECT_EQ(solve_assignment(c, 2, 2), (std::vector<int>{1, 0}));
}

TEST(Assignment, TallAndWideMatricesMatchBruteForce) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 6), cols = 1 + static_cast<int>(rng() % 6);
    std::vector<double> c(static_cast<std::size_t>(rows * cols));
    for (auto& v : c) v = (rng() % 4 == 0) ? kX : u(rng);
    const auto a = solve_assignment(c, rows, cols);
    ASSERT_EQ(a.size(), static_cast<std::size_t>(rows));
    std::vector<int> cols_used;
    int n = 0;
    for (int r = 0; r < rows; ++r) {
      const int j = a[static_cast<std::size_t>(r)];
      if (j < 0) continue;
      ASSERT_LT(j, cols);
      ASSERT_NE(c[static_cast<std::size_t>(r * cols + j)], kX);
      cols_used.push_back(j);
      ++n;
    }
    std::sort(cols_used.begin(), cols_used.end());
    EXPECT_EQ(std::adjacent_find(cols_used.begin(), cols_used.end()), cols_used.end()) << "a column used twice";
    const auto best = brute_force(c, rows, cols);
    EXPECT_EQ(n, best.first) << "trial " << trial;
    EXPECT_NEAR(assignment_cost(c, cols, a), best.second, 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, RejectsBadInput) {
  EXPECT_THROW((void)solve_assignment(std::vector<double>{1, 2, 3}, 2, 2), Error);
  EXPECT_THROW((void)solve_assignment(std::vector<double>{-1}, 1, 1), Error);
}

TEST(Assignment, SolverReusesItsWorkspace) {
  AssignmentSolver s;
  std::vector<int> out;
  s.solve(std::vector<double>{1, 2, 2, 10}, 2, 2, out);
  EXPECT_EQ(out, (std::vector<int>{1, 0}));
  s.solve(std::vector<double>{5}, 1, 1, out);
  EXPECT_EQ(out, (std::vector<int>{0}));
}

}  // namespace
}  // namespace argus::surveillance
