// CLEAR MOT: GIVEN truths and hypotheses WHEN accumulated THEN the counts of the definitions.
#include <gtest/gtest.h>

#include <vector>

#include "common/core/error.hpp"
#include "services/surveillance_tracker/core/mot_metrics.hpp"

namespace argus::surveillance {
namespace {

MotObject obj(uint64_t id, double x, double y) { return {id, {x, y}}; }

TEST(MotMetrics, PerfectTrackingScoresOne) {
  MotAccumulator acc(1.0);
  for (int k = 0; k < 10; ++k) {
    const std::vector<MotObject> t{obj(1, k, 0), obj(2, k, 5)};
    const std::vector<MotObject> h{obj(10, k + 0.1, 0), obj(11, k, 5.2)};
    acc.add_frame(t, h);
  }
  const auto s = acc.summary();
  EXPECT_EQ(s.truths, 20u);
  EXPECT_EQ(s.matches, 20u);
  EXPECT_EQ(s.id_switches, 0u);
  EXPECT_DOUBLE_EQ(s.mota, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_NEAR(s.motp_m, 0.15, 1e-12);
}

TEST(MotMetrics, MissesAndFalsePositivesAreCounted) {
  MotAccumulator acc(1.0);
  acc.add_frame(std::vector<MotObject>{obj(1, 0, 0), obj(2, 10, 0)},
                std::vector<MotObject>{obj(7, 0.2, 0), obj(8, 30, 0)});  // 2 missed, 8 false
  const auto s = acc.summary();
  EXPECT_EQ(s.matches, 1u);
  EXPECT_EQ(s.misses, 1u);
  EXPECT_EQ(s.false_positives, 1u);
  EXPECT_DOUBLE_EQ(s.mota, 0.0);  // 1 - (1 + 1) / 2
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
}

TEST(MotMetrics, ANewHypothesisIdIsOneSwitch) {
  MotAccumulator acc(1.0);
  acc.add_frame(std::vector<MotObject>{obj(1, 0, 0)}, std::vector<MotObject>{obj(5, 0, 0)});
  acc.add_frame(std::vector<MotObject>{obj(1, 1, 0)}, std::vector<MotObject>{obj(6, 1, 0)});
  EXPECT_EQ(acc.last_frame_id_switches(), 1u);
  // Back to the first hypothesis later: another switch (last match ever was 6).
  acc.add_frame(std::vector<MotObject>{obj(1, 2, 0)}, std::vector<MotObject>{obj(5, 2, 0)});
  EXPECT_EQ(acc.summary().id_switches, 2u);
}

TEST(MotMetrics, AGapDoesNotCountAsASwitch) {
  MotAccumulator acc(1.0);
  acc.add_frame(std::vector<MotObject>{obj(1, 0, 0)}, std::vector<MotObject>{obj(5, 0, 0)});
  acc.add_frame(std::vector<MotObject>{obj(1, 1, 0)}, std::vector<MotObject>{});
  acc.add_frame(std::vector<MotObject>{obj(1, 2, 0)}, std::vector<MotObject>{obj(5, 2, 0)});
  const auto s = acc.summary();
  EXPECT_EQ(s.id_switches, 0u);
  EXPECT_EQ(s.misses, 1u);
}

TEST(MotMetrics, KeepsAValidCorrespondenceOverACloserNewcomer) {
  // CLEAR MOT step 1: truth 1 stays with hypothesis 5 while it is within the threshold,
  // even if hypothesis 6 is closer.
  MotAccumulator acc(1.0);
  acc.add_frame(std::vector<MotObject>{obj(1, 0, 0)}, std::vector<MotObject>{obj(5, 0, 0)});
  acc.add_frame(std::vector<MotObject>{obj(1, 0, 0)}, std::vector<MotObject>{obj(5, 0.8, 0), obj(6, 0.1, 0)});
  const auto s = acc.summary();
  EXPECT_EQ(s.id_switches, 0u);
  EXPECT_EQ(s.false_positives, 1u);
}

TEST(MotMetrics, RejectsNonPositiveThreshold) {
  EXPECT_THROW(MotAccumulator(0.0), Error);
}

}  // namespace
}  // namespace argus::surveillance
