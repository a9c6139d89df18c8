#include <gtest/gtest.h>

#include "common/introspect/rate_meter.hpp"

namespace argus::introspect {
namespace {

TEST(RateMeter, SteadyThirtyHertz) {
  RateMeter m(50);
  for (int i = 0; i < 100; ++i) m.add(static_cast<int64_t>(i) * 33'333'333, 1000);
  const RateStats s = m.stats();
  EXPECT_EQ(s.samples, 50u);
  EXPECT_NEAR(s.rate_hz, 30.0, 1e-3);
  EXPECT_NEAR(s.min_interval_s, 0.0333333, 1e-6);
  EXPECT_NEAR(s.stddev_interval_s, 0.0, 1e-9);
  EXPECT_NEAR(s.bytes_per_s, 30000.0, 1.0);
  EXPECT_EQ(m.total(), 100u);
}

TEST(RateMeter, JitterShowsInTheSpread) {
  RateMeter m(10);
  int64_t t = 0;
  for (int i = 0; i < 10; ++i) {
    m.add(t, 0);
    t += (i % 2 == 0) ? 10'000'000 : 30'000'000;
  }
  const RateStats s = m.stats();
  EXPECT_NEAR(s.min_interval_s, 0.010, 1e-9);
  EXPECT_NEAR(s.max_interval_s, 0.030, 1e-9);
  EXPECT_GT(s.stddev_interval_s, 0.009);
}

TEST(RateMeter, TooFewSamplesGiveNoRate) {
  RateMeter m;
  EXPECT_EQ(m.stats().rate_hz, 0.0);
  m.add(5, 1);
  EXPECT_EQ(m.stats().rate_hz, 0.0);
}

}  // namespace
}  // namespace argus::introspect
