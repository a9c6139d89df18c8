#include <gtest/gtest.h>

#include "services/replay/core/playback_clock.hpp"

namespace argus::replay {
namespace {

TEST(PlaybackClock, PacesByRecordedTimeOverRate) {
  PlaybackClock c(2.0, false);
  c.start(1'000'000'000, 500);
  EXPECT_EQ(c.due_ns(1'000'000'000), 500);
  EXPECT_EQ(c.due_ns(3'000'000'000), 500 + 1'000'000'000);  // 2 s recorded at rate 2 = 1 s
}

TEST(PlaybackClock, FastPlaysEverythingAtOnce) {
  PlaybackClock c(1.0, true);
  c.start(10, 7);
  EXPECT_EQ(c.due_ns(1'000'000'000'000), 7);
}

TEST(PlaybackClock, OutOfOrderMessagesAreDueNowNotInThePast) {
  PlaybackClock c(1.0, false);
  c.start(5'000, 100);
  EXPECT_EQ(c.due_ns(4'000), 100);
}

TEST(PlaybackClock, AStepBackOfTheRecordedTimeRebasesInsteadOfBursting) {
  constexpr uint64_t s = 1'000'000'000;
  PlaybackClock c(1.0, false);
  c.start(100 * s, 0);
  // Topics interleaved a few ms out of order: no step.
  EXPECT_FALSE(c.rebase_if_stepped_back(101 * s, 1 * s));
  EXPECT_FALSE(c.rebase_if_stepped_back(101 * s - 5'000'000, 1 * s));
  EXPECT_FALSE(c.rebase_if_stepped_back(102 * s, 2 * s));
  EXPECT_EQ(c.due_ns(102 * s), static_cast<int64_t>(2 * s));
  // The recording's clock went back 30 s at wall 2.1 s: the message plays now, and the next
  // ones keep their recorded spacing from it (not 30 s of them at once).
  EXPECT_TRUE(c.rebase_if_stepped_back(72 * s, static_cast<int64_t>(21 * s / 10)));
  EXPECT_EQ(c.due_ns(72 * s), static_cast<int64_t>(21 * s / 10));
  EXPECT_FALSE(c.rebase_if_stepped_back(73 * s, static_cast<int64_t>(22 * s / 10)));
  EXPECT_EQ(c.due_ns(73 * s), static_cast<int64_t>(31 * s / 10));
  // Exactly the threshold back is interleaving, not a step.
  EXPECT_FALSE(c.rebase_if_stepped_back(72 * s, 3 * s));
}

}  // namespace
}  // namespace argus::replay
