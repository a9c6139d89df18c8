// The shapes of a sample for `argus topic echo`, and the QoS matching rules `argus topic info`
// warns with.
#include <gtest/gtest.h>

#include "common/core/error.hpp"
#include "common/dds/discovery.hpp"
#include "common/introspect/json_fields.hpp"
#include "common/introspect/monitor.hpp"

namespace argus::introspect {
namespace {

class JsonFields : public ::testing::Test {
 protected:
  void SetUp() override { reg_.load_folder(ARGUS_IDL_DIR); }
  std::string error_of(const std::string& type, const std::string& path) {
    try {
      check_field_path(*reg_.find(type), path);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  idl::TypeRegistry reg_;
};

TEST_F(JsonFields, PathsAreCheckedAgainstTheTypeBeforeAnySample) {
  EXPECT_EQ(error_of("argus::msg::TrackList", "header.stamp_ns"), "");
  EXPECT_EQ(error_of("argus::msg::TrackList", "tracks[0].ground_m.x"), "");
  EXPECT_EQ(error_of("argus::msg::TrackList", "tracks.3.id"), "");
  EXPECT_EQ(error_of("argus::msg::CameraInfo", "distortion[4]"), "");
  EXPECT_NE(error_of("argus::msg::CameraInfo", "distortion[5]").find("distortion has 5 elements"), std::string::npos);
  EXPECT_NE(error_of("argus::msg::TrackList", "tracks.id").find("tracks is an array: 'id' is not an index"),
            std::string::npos);
  EXPECT_NE(error_of("argus::msg::TrackList", "trcks").find("has no field 'trcks' (fields: header, frame_index"),
            std::string::npos);
  EXPECT_NE(error_of("argus::msg::TrackList", "frame_index.x").find("frame_index has no fields"), std::string::npos);
}

TEST_F(JsonFields, SelectDropFlattenAndCsv) {
  const json s = json::parse(R"({"header": {"stamp_ns": 5, "frame_id": "a,b"}, "n": 2,
                                 "tracks": [{"id": 1}, {"id": 2}], "data": {"bytes": 900, "fnv1a": "00ff"}})");
  EXPECT_EQ(select_field(s, "tracks[1].id"), 2);
  EXPECT_EQ(select_field(s, "tracks.1.id"), 2);
  EXPECT_TRUE(select_field(s, "tracks[7].id").is_null());  // a shorter sequence this time
  EXPECT_EQ(without_arrays(s).dump(), R"({"header":{"stamp_ns":5,"frame_id":"a,b"},"n":2})");
  const auto cells = flatten(s);
  std::vector<std::string> names;
  for (const auto& [n, v] : cells) names.push_back(n);
  EXPECT_EQ(names, (std::vector<std::string>{"header.stamp_ns", "header.frame_id", "n", "tracks[0].id",
                                              "tracks[1].id", "data.bytes"}));
  EXPECT_EQ(flatten(json(3), "confirmed").front().first, "confirmed");
  EXPECT_EQ(csv_field(json("a,b")), "\"a,b\"");
  EXPECT_EQ(csv_field(json("say \"hi\"")), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field(json(1.5)), "1.5");
  EXPECT_EQ(csv_field(json()), "");
}

TEST(QosMatching, TheRequestedOfferedRulesNameThePolicy) {
  dds::EndpointQos w, r;
  w.reliable = true;
  w.durability = 1;
  EXPECT_FALSE(dds::incompatible_policy(w, r));  // a best-effort volatile reader takes anything
  r.reliable = true;
  r.durability = 1;
  EXPECT_FALSE(dds::incompatible_policy(w, r));
  w.reliable = false;
  EXPECT_NE(dds::incompatible_policy(w, r)->find("RELIABILITY"), std::string::npos);
  w.reliable = true;
  w.durability = 0;
  EXPECT_EQ(*dds::incompatible_policy(w, r), "DURABILITY: the reader asks transient_local, the writer offers volatile");
  w.durability = 1;
  r.deadline_s = 0.1;
  EXPECT_NE(dds::incompatible_policy(w, r)->find("DEADLINE"), std::string::npos);  // the writer promises none
  w.deadline_s = 0.05;
  EXPECT_FALSE(dds::incompatible_policy(w, r));
  r.exclusive_ownership = true;
  EXPECT_NE(dds::incompatible_policy(w, r)->find("OWNERSHIP"), std::string::npos);
  r.exclusive_ownership = false;
  w.partitions = {"a"};
  EXPECT_EQ(*dds::incompatible_policy(w, r), "PARTITION: no partition in common");
  r.partitions = {"b", "a"};
  EXPECT_FALSE(dds::incompatible_policy(w, r));
}

}  // namespace
}  // namespace argus::introspect

namespace argus::introspect {
namespace {

TEST(MonitorScreen, OneLinePerTopicAndServiceWithTheirFigures) {
  MonitorSnapshot s;
  s.domain = 45;
  s.clock = "12:00:01";
  s.topics.push_back({"camera/image", "argus::msg::Image", 1, 2, 30.0, 33.18, 0.41, 300, 2});
  s.services.push_back({"camera", "RUNNING", "publishing", 1234, 0, 300, 0, 0, 0.5});
  s.services.push_back({"tracker", "RUNNING", "tracking", 1235, 300, 300, 1, 0, 7.0});
  const std::string screen = render_monitor(s, 200);
  EXPECT_NE(screen.find("argus monitor  domain 45  12:00:01  1 topics, 2 services"), std::string::npos) << screen;
  const auto row = screen.find("camera/image");
  ASSERT_NE(row, std::string::npos);
  const std::string line = screen.substr(row, screen.find('\n', row) - row);
  EXPECT_NE(line.find("30.0"), std::string::npos) << line;
  EXPECT_NE(line.find("33.18"), std::string::npos) << line;
  EXPECT_NE(line.find("0.41"), std::string::npos) << line;
  EXPECT_NE(line.find("1/2"), std::string::npos) << line;
  EXPECT_NE(screen.find("tracker               RUNNING?"), std::string::npos) << screen;  // no heartbeat for 7 s
  const std::string narrow = render_monitor(s, 40);
  for (size_t at = 0, next; (next = narrow.find('\n', at)) != std::string::npos; at = next + 1) {
    EXPECT_LE(next - at, 40u);  // every line cut at the width
  }
}

}  // namespace
}  // namespace argus::introspect
