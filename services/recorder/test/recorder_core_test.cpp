#include <gtest/gtest.h>

#include "tests/support/cdr.hpp"

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/systemPubSubTypes.h"
#include "common/core/error.hpp"
#include "services/recorder/core/publish_time.hpp"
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
  EXPECT_EQ(leading_stamp_ns(*reg.find("argus::msg::Image"), serialize<msg::ImagePubSubType>(image)),
            1'700'000'000'123'456'789LL);
  msg::Clock clock;
  clock.stamp_ns(-42);
  EXPECT_EQ(leading_stamp_ns(*reg.find("argus::msg::Clock"), serialize<msg::ClockPubSubType>(clock)), -42);
  // Geometry types have no stamp.
  EXPECT_FALSE(has_leading_stamp(*reg.find("argus::msg::Pose")));
  EXPECT_FALSE(leading_stamp_ns(*reg.find("argus::msg::Image"), std::vector<uint8_t>{0, 1, 0, 0}).has_value());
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

}  // namespace
}  // namespace argus::recorder
