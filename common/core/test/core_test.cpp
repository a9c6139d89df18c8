#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/core/checksum.hpp"
#include "common/core/error.hpp"
#include "common/core/geometry.hpp"
#include "common/core/log.hpp"
#include "common/core/statistics.hpp"
#include "common/core/time.hpp"
#include "common/core/utf8.hpp"

namespace argus {
namespace {

TEST(Fnv1a64, MatchesPublishedTestVectors) {
  // Reference values of the FNV-1a 64-bit specification.
  EXPECT_EQ(fnv1a64({}), 0xcbf29ce484222325ULL);
  const std::string a = "a";
  EXPECT_EQ(fnv1a64({reinterpret_cast<const uint8_t*>(a.data()), a.size()}),
            0xaf63dc4c8601ec8cULL);
  const std::string foobar = "foobar";
  EXPECT_EQ(fnv1a64({reinterpret_cast<const uint8_t*>(foobar.data()), foobar.size()}),
            0x85944171f73967e8ULL);
}

TEST(Time, ConvertsBetweenSecondsAndNanoseconds) {
  EXPECT_EQ(time::s_to_ns(1.5), 1'500'000'000);
  EXPECT_EQ(time::s_to_ns(-0.25), -250'000'000);
  EXPECT_DOUBLE_EQ(time::ns_to_s(2'000'000'000), 2.0);
  EXPECT_DOUBLE_EQ(time::ns_to_ms(1'500'000), 1.5);
}

TEST(Time, PeriodOfRate) {
  EXPECT_EQ(time::period_ns(30.0), 33'333'333);
  EXPECT_EQ(time::period_ns(1000.0), 1'000'000);
  EXPECT_EQ(time::period_ns(0.0), 0);   // as fast as possible
  EXPECT_EQ(time::period_ns(-1.0), 0);
}

TEST(Time, ClocksAdvance) {
  const int64_t m0 = time::monotonic_ns();
  const int64_t w0 = time::wall_clock_ns();
  EXPECT_GE(time::monotonic_ns(), m0);
  EXPECT_GT(w0, 1'600'000'000LL * time::kNsPerSec);  // after 2020: an epoch clock
}

TEST(ClockStepDetector, SeesStepsBothWaysAndNotSlewOrJitter) {
  using time::kNsPerMs;
  using time::kNsPerSec;
  time::ClockStepDetector d;
  const int64_t wall0 = 1'797'000'000 * kNsPerSec;
  EXPECT_FALSE(d.update(wall0, 5 * kNsPerSec));  // the first reading only sets the offset
  // 10 minutes of 30 Hz readings slewing at NTP's maximum 500 ppm, with 20 ms of jitter.
  int64_t wall = wall0, mono = 5 * kNsPerSec;
  for (int i = 0; i < 18000; ++i) {
    mono += 33 * kNsPerMs;
    wall += 33 * kNsPerMs + 33 * kNsPerMs / 2000 + ((i % 2) != 0 ? 20 : -20) * kNsPerMs;
    ASSERT_FALSE(d.update(wall, mono)) << "reading " << i;
  }
  EXPECT_EQ(d.steps(), 0u);
  // The wall clock goes back 30 s between two readings 33 ms apart.
  mono += 33 * kNsPerMs;
  wall += 33 * kNsPerMs - 30 * kNsPerSec;
  auto step = d.update(wall, mono);
  ASSERT_TRUE(step);
  EXPECT_LT(std::abs(step->step_ns + 30 * kNsPerSec), 50 * kNsPerMs);
  EXPECT_EQ(step->wall_ns, wall);
  // The next readings are steady again, then it jumps an hour ahead.
  mono += 33 * kNsPerMs;
  wall += 33 * kNsPerMs;
  EXPECT_FALSE(d.update(wall, mono));
  mono += 33 * kNsPerMs;
  wall += 33 * kNsPerMs + 3600 * kNsPerSec;
  step = d.update(wall, mono);
  ASSERT_TRUE(step);
  EXPECT_EQ(step->step_ns, 3600 * kNsPerSec);
  EXPECT_EQ(d.steps(), 2u);
}

TEST(ClockStepDetector, ToleranceIsTheBoundary) {
  time::ClockStepDetector d(100);
  (void)d.update(1000, 0);
  EXPECT_FALSE(d.update(1100, 0));   // +100 ns: within
  EXPECT_TRUE(d.update(1201, 0));    // +101 ns: a step
  EXPECT_FALSE(d.update(1101, 0));   // -100 ns: within
  EXPECT_TRUE(d.update(1000, 0));    // -101 ns: a step
}

TEST(SteadyWallClock, IsTheWallClockAtTheFirstReadingPlusMonotonicTime) {
  time::SteadyWallClock c;
  const int64_t mono = time::monotonic_ns();
  const int64_t first = c.at(mono);
  EXPECT_NEAR(static_cast<double>(first), static_cast<double>(time::wall_clock_ns()), 1e9);
  EXPECT_EQ(c.at(mono + 5 * time::kNsPerSec) - first, 5 * time::kNsPerSec);
  EXPECT_EQ(c.at(mono - 7) - first, -7);
}

TEST(Log, ParsesLevelNames) {
  log::Level l{};
  ASSERT_TRUE(log::parse_level("warn", &l));
  EXPECT_EQ(l, log::Level::kWarn);
  ASSERT_TRUE(log::parse_level("debug", &l));
  EXPECT_EQ(l, log::Level::kDebug);
  EXPECT_FALSE(log::parse_level("verbose", &l));
  EXPECT_FALSE(log::parse_level("", &l));
}

TEST(Log, LevelFiltersRecords) {
  const log::Level saved = log::level();
  log::set_level(log::Level::kError);
  int evaluated = 0;
  ARGUS_INFO("not evaluated " << ++evaluated);
  EXPECT_EQ(evaluated, 0);  // the stream expression of a filtered record never runs
  ARGUS_ERROR("evaluated " << ++evaluated);
  EXPECT_EQ(evaluated, 1);
  log::set_level(saved);
}

TEST(Error, CarriesItsExitCode) {
  const Error u = usage_error("bad flag");
  EXPECT_EQ(u.code(), ExitCode::kUsage);
  EXPECT_EQ(static_cast<int>(u.code()), 2);
  EXPECT_STREQ(u.what(), "bad flag");
  EXPECT_EQ(static_cast<int>(runtime_error("x").code()), 1);
}

TEST(Geometry, QuaternionFromRpyFollowsZyxConvention) {
  // Yaw of 90 degrees maps x onto y.
  const auto q = geometry::quaternion_from_rpy(0, 0, geometry::deg_to_rad(90));
  const Eigen::Vector3d v = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 1.0, 1e-12);
  // Roll, then pitch, then yaw (R = Rz Ry Rx): compare with the product of single rotations.
  const double r = 0.1, p = -0.4, y = 1.2;
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_TRUE(geometry::quaternion_from_rpy(r, p, y).toRotationMatrix().isApprox(expected, 1e-12));
}

TEST(Utf8, KeepsValidTextAndReplacesBadBytes) {
  EXPECT_EQ(valid_utf8(""), "");
  EXPECT_EQ(valid_utf8("camera/image"), "camera/image");
  EXPECT_EQ(valid_utf8("\xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"), "\xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80");
  const std::string bad = "\xEF\xBF\xBD";
  EXPECT_EQ(valid_utf8("a\x99z"), "a" + bad + "z");             // stray continuation byte
  EXPECT_EQ(valid_utf8("\xC3"), bad);                          // torn sequence at the end
  EXPECT_EQ(valid_utf8("\xC0\xAF"), bad + bad);                 // overlong '/'
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), bad + bad + bad);        // surrogate U+D800
  EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80"), bad + bad + bad + bad);  // above U+10FFFF
  EXPECT_EQ(valid_utf8(std::string("a\0b", 3)), std::string("a\0b", 3));
}

TEST(Statistics, PercentileIsTheNearestRank) {
  EXPECT_EQ(percentile({}, 0.5), 0.0);
  EXPECT_EQ(percentile({3, 1, 2}, 0.5), 2.0);
  EXPECT_EQ(percentile({3, 1, 2}, 0.0), 1.0);
  EXPECT_EQ(percentile({3, 1, 2}, 1.0), 3.0);
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_EQ(percentile(v, 0.95), 95.0);  // rank 0.95 × 99 = 94.05 → the 95th value
  EXPECT_EQ(percentile(v, 7.0), 100.0);  // clamped
  EXPECT_EQ(percentile(v, std::nan("")), 0.0);
}

}  // namespace
}  // namespace argus
