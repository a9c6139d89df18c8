#include <gtest/gtest.h>

#include "tests/support/cdr.hpp"

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/systemPubSubTypes.h"
#include "common/core/error.hpp"
#include "common/idl/leading_stamp.hpp"
#include "services/recorder/core/snapshot_buffer.hpp"
#include "common/core/topic_filter.hpp"
#include "services/recorder/node.hpp"

namespace argus::recorder {
namespace {

TEST(TopicFilter, AllByDefaultListsAndExpressions) {
  EXPECT_TRUE(TopicFilter({}, "", "").selected("anything"));
  const TopicFilter list({"a", "b"}, "", "");
  EXPECT_TRUE(list.selected("a"));
  EXPECT_FALSE(list.selected("c"));
  const TopicFilter re({"x"}, "camera/.*", ".*/camera_info");
  EXPECT_TRUE(re.selected("x"));
  EXPECT_TRUE(re.selected("camera/image"));
  EXPECT_FALSE(re.selected("camera/camera_info"));  // exclude wins
  EXPECT_FALSE(re.selected("system/status"));
  EXPECT_FALSE(TopicFilter({}, "", "system/.*").selected("system/status"));
  EXPECT_THROW(TopicFilter({}, "([", ""), Error);
}

template <typename PubSubType>
std::vector<uint8_t> serialize(typename PubSubType::type& m) {
  return argus::test::serialize_sample<PubSubType>(m);
}

TEST(PublishTime, ReadsTheHeaderStampOfAnyArgusMessage) {
  idl::TypeRegistry reg;
  reg.load_folder(ARGUS_IDL_DIR);
  msg::Image image;
  image.header().stamp_ns(1'700'000'000'123'456'789LL);
  image.data().assign(10, 1);
  EXPECT_EQ(idl::leading_stamp_ns(*reg.find("argus::msg::Image"), serialize<msg::ImagePubSubType>(image)),
            1'700'000'000'123'456'789LL);
  msg::Clock clock;
  clock.stamp_ns(-42);
  EXPECT_EQ(idl::leading_stamp_ns(*reg.find("argus::msg::Clock"), serialize<msg::ClockPubSubType>(clock)), -42);
  // Geometry types have no stamp.
  EXPECT_FALSE(idl::has_leading_stamp(*reg.find("argus::msg::Pose")));
  EXPECT_FALSE(idl::leading_stamp_ns(*reg.find("argus::msg::Image"), std::vector<uint8_t>{0, 1, 0, 0}).has_value());
}

TEST(RecorderNames, SplitPartsAreNumbered) {
  EXPECT_EQ(part_path("/d/run.mcap", 3, true), "/d/run_003.mcap");
  EXPECT_EQ(part_path("/d/run.mcap", 3, false), "/d/run.mcap");
}

TEST(RecorderSummary, ListsEveryTopicWithStoredAndLost) {
  RecordSummary s;
  s.files = {"a.mcap"};
  s.topics = {{"camera/image", "argus::msg::Image", 300, 2, 1000}, {"system/status", "argus::msg::ServiceStatus", 5, 0, 10}};
  s.elapsed_s = 10;
  s.bytes_written = 2'000'000;
  const std::string text = format_summary(s);
  EXPECT_NE(text.find("305 messages from 2 topics"), std::string::npos) << text;
  EXPECT_NE(text.find("2 lost"), std::string::npos) << text;
  EXPECT_NE(text.find("camera/image"), std::string::npos) << text;
}

TEST(SnapshotBuffer, KeepsTheWindowOfLogTimeAndItsByteBound) {
  SnapshotBuffer b(1'000'000'000, 10'000);
  for (uint64_t i = 0; i < 30; ++i) b.add({"a", static_cast<uint32_t>(i), i * 100'000'000, 0, std::vector<uint8_t>(100)});
  // Samples at 0.0 .. 2.9 s: the last second is 1.9 .. 2.9 s.
  ASSERT_EQ(b.samples().size(), 11u);
  EXPECT_EQ(b.samples().front().sequence, 19u);
  EXPECT_EQ(b.samples().back().sequence, 29u);
  EXPECT_EQ(b.aged_out(), 19u);
  EXPECT_EQ(b.bytes(), 1100u);
  // A burst of big samples inside the window: the byte bound lets the oldest go.
  for (uint32_t i = 0; i < 5; ++i) b.add({"b", i, 2'950'000'000, 0, std::vector<uint8_t>(4000)});
  EXPECT_LE(b.bytes(), 10'000u);
  EXPECT_EQ(b.samples().back().topic, "b");
  EXPECT_GT(b.pushed_out(), 0u);
  // One sample larger than the bound is still kept (the newest always is).
  b.add({"c", 0, 3'000'000'000, 0, std::vector<uint8_t>(20'000)});
  ASSERT_EQ(b.samples().size(), 1u);
  EXPECT_EQ(b.samples().front().topic, "c");
}

TEST(SnapshotPath, NamesTheSnapshotsBesideTheOutput) {
  EXPECT_EQ(snapshot_path("/r/run.mcap", 0), "/r/run_snapshot_000.mcap");
  EXPECT_EQ(snapshot_path("run.mcap", 12), "run_snapshot_012.mcap");
}

}  // namespace
}  // namespace argus::recorder
