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
  EXPECT_NEAR(s.motp, 0.15, 1e-12);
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
  EXPECT_THROW((void)MotAccumulator::for_boxes(1.0), Error);
  EXPECT_THROW((void)MotAccumulator::for_boxes(-0.1), Error);
}

TEST(MotMetrics, BoxesMatchByIntersectionOverUnion) {
  EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {20, 0, 10, 10}), 0.0);
  EXPECT_DOUBLE_EQ(iou({0, 0, 0, 10}, {0, 0, 10, 10}), 0.0);
  auto acc = MotAccumulator::for_boxes(0.3);
  // IoU 1/3 > 0.3 matches; a box half-overlapping its truth sideways (IoU 1/3) too; a part
  // of a person (IoU 0.25) does not.
  acc.add_frame(std::vector<MotBox>{{1, {0, 0, 10, 20}}, {2, {50, 0, 10, 20}}},
                std::vector<MotBox>{{7, {5, 0, 10, 20}}, {8, {50, 0, 10, 5}}});
  const auto s = acc.summary();
  EXPECT_EQ(s.matches, 1u);
  EXPECT_EQ(s.misses, 1u);
  EXPECT_EQ(s.false_positives, 1u);
  EXPECT_NEAR(s.motp, 1.0 - 1.0 / 3.0, 1e-12);  // 1 − IoU of the match
}

TEST(MotMetrics, Idf1CountsTheBestOneToOneIdentityOverTheWholeSequence) {
  // GIVEN truth 1 followed by hypothesis 5 for 6 frames, then by 6 for 4 frames (a switch),
  // and truth 2 by 7 throughout WHEN scored THEN MOTA counts one switch, and IDF1 gives
  // truth 1 only its best hypothesis (5: 6 frames): IDTP = 6 + 10, IDF1 = 2·16 / (20 + 20).
  MotAccumulator acc(1.0);
  for (int k = 0; k < 10; ++k) {
    const std::vector<MotObject> t{obj(1, k, 0), obj(2, k, 5)};
    const std::vector<MotObject> h{obj(k < 6 ? 5 : 6, k, 0), obj(7, k, 5)};
    acc.add_frame(t, h);
  }
  const auto s = acc.summary();
  EXPECT_EQ(s.id_switches, 1u);
  EXPECT_EQ(s.truth_ids, 2u);
  EXPECT_EQ(s.hypothesis_ids, 3u);
  EXPECT_EQ(s.idtp, 16u);
  EXPECT_DOUBLE_EQ(s.idf1, 32.0 / 40.0);
  EXPECT_DOUBLE_EQ(s.idp, 16.0 / 20.0);
  EXPECT_DOUBLE_EQ(s.idr, 16.0 / 20.0);
  EXPECT_DOUBLE_EQ(s.id_switches_per_100_tracks(), 50.0);
}

TEST(MotMetrics, Idf1TakesTheBestTotalNotTheMostPairs) {
  // A with X for 10 frames, A with Y once, B with X once, B never with Y: the best one-to-one
  // assignment is A-X (IDTP 10), not A-Y + B-X (2 pairs, IDTP 2).
  MotAccumulator acc(1.0);
  for (int k = 0; k < 10; ++k) {
    acc.add_frame(std::vector<MotObject>{obj(1, 0, 0)}, std::vector<MotObject>{obj(20, 0, 0)});  // A-X
  }
  acc.add_frame(std::vector<MotObject>{obj(1, 0, 0), obj(2, 50, 0)},
                std::vector<MotObject>{obj(21, 0, 0), obj(20, 50, 0)});  // A-Y, B-X
  EXPECT_EQ(acc.summary().idtp, 10u);
}

TEST(MotMetrics, SequencesCombineByTheirCountsNotByAveragingTheirRates) {
  MotAccumulator a(1.0), b(1.0);
  for (int k = 0; k < 9; ++k) a.add_frame(std::vector<MotObject>{obj(1, k, 0)}, std::vector<MotObject>{obj(5, k, 0)});
  b.add_frame(std::vector<MotObject>{obj(1, 0, 0)}, std::vector<MotObject>{});  // one miss
  const std::vector<MotSummary> parts{a.summary(), b.summary()};
  const MotSummary s = combined(parts);
  EXPECT_EQ(s.truths, 10u);
  EXPECT_EQ(s.misses, 1u);
  EXPECT_EQ(s.truth_ids, 2u);  // each sequence has its own identities
  EXPECT_EQ(s.idtp, 9u);
  EXPECT_DOUBLE_EQ(s.mota, 0.9);  // not (1 + 0) / 2
  EXPECT_DOUBLE_EQ(s.idf1, 18.0 / 19.0);
}

TEST(MotMetrics, Idf1IsOneForPerfectTrackingAndZeroWithoutMatches) {
  MotAccumulator perfect(1.0), none(1.0);
  for (int k = 0; k < 5; ++k) {
    perfect.add_frame(std::vector<MotObject>{obj(1, k, 0)}, std::vector<MotObject>{obj(9, k, 0)});
    none.add_frame(std::vector<MotObject>{obj(1, k, 0)}, std::vector<MotObject>{obj(9, k + 50, 0)});
  }
  EXPECT_DOUBLE_EQ(perfect.summary().idf1, 1.0);
  EXPECT_DOUBLE_EQ(none.summary().idf1, 0.0);
  EXPECT_EQ(none.summary().idtp, 0u);
}

}  // namespace
}  // namespace argus::surveillance
