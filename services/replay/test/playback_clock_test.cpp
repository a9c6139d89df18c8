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

}  // namespace
}  // namespace argus::replay
