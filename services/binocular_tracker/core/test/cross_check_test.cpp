// Cross-check of the head's target against the surveillance tracker's ground position (seed
// 001 §2.1).
#include <gtest/gtest.h>

#include <cmath>

#include "common/core/error.hpp"
#include "services/binocular_tracker/core/cross_check.hpp"

namespace argus::gaze {
namespace {

TEST(CrossCheck, ComparesHorizontalPositionsOnly) {
  const CrossCheckResult r = cross_check({3.0, 4.0, 1.0}, {3.0, 4.5}, 1.5);
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_NEAR(r.distance_m, 0.5, 1e-12);  // the 1 m height is not a disagreement
  EXPECT_FALSE(r.disagree);
  EXPECT_TRUE(cross_check({3.0, 4.0, 1.0}, {5.0, 4.0}, 1.5).disagree);
  EXPECT_EQ(cross_check({std::nan(""), 4.0, 1.0}, {5.0, 4.0}, 1.5).status, Status::kNonFinite);
}

TEST(CrossChecker, FlagsAfterConsecutiveDisagreements) {
  CrossCheckParams p;
  p.max_distance_m = 1.0;
  p.min_consecutive = 3;
  CrossChecker c(p);
  const Eigen::Vector3d head(0, 0, 1);
  c.check(head, {2.0, 0.0});
  c.check(head, {2.0, 0.0});
  EXPECT_FALSE(c.flagged());
  c.check(head, {0.2, 0.0});  // agreement resets the run
  EXPECT_EQ(c.consecutive_disagreements(), 0);
  for (int k = 0; k < 2; ++k) c.check(head, {0.0, 3.0});
  c.check(head, {std::nan(""), 0.0});  // not compared: neither counts nor resets
  EXPECT_FALSE(c.flagged());
  c.check(head, {0.0, 3.0});
  EXPECT_TRUE(c.flagged());
  c.reset();
  EXPECT_FALSE(c.flagged());
}

TEST(CrossChecker, RejectsBadParams) {
  CrossCheckParams p;
  p.max_distance_m = -1.0;
  EXPECT_THROW(CrossChecker{p}, Error);
  p = {};
  p.min_consecutive = 0;
  EXPECT_THROW(CrossChecker{p}, Error);
}

}  // namespace
}  // namespace argus::gaze
