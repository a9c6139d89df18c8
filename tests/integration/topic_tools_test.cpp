// argus topic list / echo / hz / pub / info / delay / bw against a running scenario.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "common/dds/qos_profiles.hpp"
#include "common/dds/raw_type.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

std::string manifest(const std::string& topic) {
  return "process {\n"
         "  name: \"camera\"\n"
         "  binary: \"argus-camera\"\n"
         "  args: [\"--topic\", \"" + topic + "\", \"--rate\", \"25\"]\n"
         "}\n";
}

struct CmdResult {
  int code;
  std::string out, err;
};

CmdResult argus_cmd(uint32_t domain, const std::vector<std::string>& args) {
  std::vector<std::string> a = args;
  a.push_back("--domain");
  a.push_back(std::to_string(domain));
  Process p(binary_path("argus"), a);
  const auto code = p.wait(60s);
  return {code.value_or(-1), p.out(), p.err()};
}

class TopicTools : public ::testing::Test {
 protected:
  std::string topic_ = unique_name("tools") + "/image";
  Scenario s_{write_temp_file("launch.pbtxt", manifest(topic_))};
};

TEST_F(TopicTools, ListShowsTopicsTypesAndPublishers) {
  ASSERT_TRUE(s_.wait_ready(30s)) << s_.output();
  const CmdResult r = argus_cmd(s_.domain(), {"topic", "list", "--json", "--wait", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto topics = nlohmann::json::parse(r.out);
  bool image = false, status = false;
  for (const auto& t : topics) {
    if (t["topic"] == topic_) {
      image = true;
      EXPECT_EQ(t["type"], "argus::msg::Image");
      EXPECT_EQ(t["publishers"][0], "camera");
    }
    if (t["topic"] == "system/status") status = true;
  }
  EXPECT_TRUE(image) << r.out;
  EXPECT_TRUE(status) << r.out;
  EXPECT_EQ(s_.stop(), 0);
  s_.expect_clean();
}

TEST_F(TopicTools, EchoPrintsMessagesAsJson) {
  ASSERT_TRUE(s_.wait_ready(30s)) << s_.output();
  const CmdResult r = argus_cmd(s_.domain(), {"topic", "echo", topic_, "-n", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int n = 0;
  uint64_t last_seq = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["width_px"], 640);
    EXPECT_EQ(j["encoding"], "bgr8");
    EXPECT_EQ(j["data"]["bytes"], 640 * 480 * 3);
    if (n > 0) {
      EXPECT_GT(j["header"]["seq"].get<uint64_t>(), last_seq);
    }
    last_seq = j["header"]["seq"].get<uint64_t>();
    ++n;
  }
  EXPECT_EQ(n, 3) << r.out;
  EXPECT_EQ(s_.stop(), 0);
  s_.expect_clean();
}

TEST_F(TopicTools, HzMeasuresTheRate) {
  ASSERT_TRUE(s_.wait_ready(30s)) << s_.output();
  const CmdResult r = argus_cmd(s_.domain(), {"topic", "hz", topic_, "-n", "40"});
  ASSERT_EQ(r.code, 0) << r.err;
  // The last line holds the rate over the window.
  const auto pos = r.out.rfind("rate ");
  ASSERT_NE(pos, std::string::npos) << r.out;
  const double hz = std::stod(r.out.substr(pos + 5));
  EXPECT_NEAR(hz, 25.0, 2.5) << r.out;
  EXPECT_EQ(s_.stop(), 0);
  s_.expect_clean();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST_F(TopicTools, EchoPrintsOneFieldAsCsvAndLeavesArraysOut) {
  ASSERT_TRUE(s_.wait_ready(30s)) << s_.output();
  const CmdResult csv = argus_cmd(s_.domain(), {"topic", "echo", topic_, "--field", "header.seq", "--csv", "-n", "3"});
  ASSERT_EQ(csv.code, 0) << csv.err;
  const auto rows = lines_of(csv.out);
  ASSERT_EQ(rows.size(), 4u) << csv.out;
  EXPECT_EQ(rows[0], "header.seq");
  EXPECT_LT(std::stoull(rows[1]), std::stoull(rows[2]));
  const CmdResult plain = argus_cmd(s_.domain(), {"topic", "echo", topic_, "--no-arrays", "-n", "1"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  const auto j = nlohmann::json::parse(plain.out);
  EXPECT_FALSE(j.contains("data"));
  EXPECT_EQ(j["width_px"], 640);
  const CmdResult bad = argus_cmd(s_.domain(), {"topic", "echo", topic_, "--field", "hedaer.seq", "-n", "1"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("argus::msg::Image has no field 'hedaer' (fields: header, width_px"), std::string::npos)
      << bad.err;
  EXPECT_EQ(s_.stop(), 0);
  s_.expect_clean();
}

TEST_F(TopicTools, DelayAndBandwidthOfTheCamera) {
  ASSERT_TRUE(s_.wait_ready(30s)) << s_.output();
  const CmdResult d = argus_cmd(s_.domain(), {"topic", "delay", topic_, "-n", "20", "--json"});
  ASSERT_EQ(d.code, 0) << d.err;
  const auto last = nlohmann::json::parse(lines_of(d.out).back());
  EXPECT_EQ(last["messages"], 20);
  // Real-time stamps: the frame's stamp is taken before it is written, so stamp -> receive is
  // at least write -> receive, and both are short on one machine.
  EXPECT_GE(last["stamp_to_receive_ms"]["mean"].get<double>(), last["write_to_receive_ms"]["mean"].get<double>());
  EXPECT_GT(last["write_to_receive_ms"]["min"].get<double>(), 0.0);
  EXPECT_LT(last["stamp_to_receive_ms"]["mean"].get<double>(), 1000.0);
  const CmdResult b = argus_cmd(s_.domain(), {"topic", "bw", topic_, "-n", "30", "--json"});
  ASSERT_EQ(b.code, 0) << b.err;
  const auto bw = nlohmann::json::parse(lines_of(b.out).back());
  const double frame = 640.0 * 480 * 3;
  EXPECT_GT(bw["size_bytes"]["min"].get<double>(), frame);  // pixels plus the header's bytes
  EXPECT_LT(bw["size_bytes"]["max"].get<double>(), frame + 200);
  // About 25 frames a second (a loaded machine delivers some late or in bursts).
  EXPECT_NEAR(bw["bytes_per_s"].get<double>() / (25 * frame), 1.0, 0.5) << b.out;
  EXPECT_EQ(s_.stop(), 0);
  s_.expect_clean();
}

TEST(TopicToolsPub, ASampleTypedAsYamlReachesAnEchoOfItsType) {
  DomainLease d;
  const std::string topic = unique_name("pub") + "/tracks";
  std::vector<std::string> echo_args = {"topic", "echo", topic, "-n", "2", "--wait", "30", "--domain",
                                        std::to_string(d.id())};
  Process echo(binary_path("argus"), echo_args);
  const CmdResult pub = argus_cmd(d.id(), {"topic", "pub", topic, "--type", "argus::msg::TrackList",
                                           "{frame_index: 7, tracks: [{id: 3, state: TRACK_CONFIRMED, ground_m: {x: 1.5}}]}",
                                           "-n", "2", "-r", "10", "--wait-matched", "1", "--wait", "30"});
  ASSERT_EQ(pub.code, 0) << pub.err;
  ASSERT_EQ(echo.wait(30s), 0) << echo.err();
  const auto rows = lines_of(echo.out());
  ASSERT_EQ(rows.size(), 2u) << echo.out();
  const auto j = nlohmann::json::parse(rows[1]);
  EXPECT_EQ(j["frame_index"], 7);
  EXPECT_EQ(j["tracks"][0]["state"], "TRACK_CONFIRMED");
  EXPECT_EQ(j["tracks"][0]["ground_m"]["x"], 1.5);
  EXPECT_EQ(j["tracks"][0]["hits"], 0);  // left out: zero
  const CmdResult bad = argus_cmd(d.id(), {"topic", "pub", topic, "--type", "argus::msg::TrackList",
                                           "{tracks: [{stat: 1}]}", "--once", "--wait", "1"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("tracks[0].stat: argus::msg::Track has no field 'stat'"), std::string::npos) << bad.err;
}

TEST(TopicToolsInfo, NamesThePolicyOfAWriterAndReaderThatCannotMatch) {
  DomainLease d;
  dds::ParticipantOptions po;
  po.domain_id = d.id();
  po.name = "qos_test";
  dds::Participant p(po);
  const std::string topic = unique_name("info") + "/tracks";
  // A reader that asks for the history and a volatile writer (no argus profile makes one:
  // Fast DDS writers default to TRANSIENT_LOCAL): DURABILITY keeps them apart.
  dds::RawReader reader(p, topic, "argus::msg::TrackList", qos::kLosslessHistory);
  namespace fd = eprosima::fastdds::dds;
  auto* description = p.native()->lookup_topicdescription(topic);
  ASSERT_NE(description, nullptr);
  fd::Publisher* publisher = p.native()->create_publisher(fd::PUBLISHER_QOS_DEFAULT);
  fd::DataWriterQos wq = fd::DATAWRITER_QOS_DEFAULT;
  wq.durability().kind = fd::VOLATILE_DURABILITY_QOS;
  wq.data_sharing().off();
  fd::DataWriter* writer = publisher->create_datawriter(static_cast<fd::Topic*>(description), wq);
  ASSERT_NE(writer, nullptr);
  const CmdResult r = argus_cmd(d.id(), {"topic", "info", topic, "-v", "--wait", "3"});
  publisher->delete_datawriter(writer);
  p.native()->delete_publisher(publisher);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("1 writer(s), 1 reader(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("writer of qos_test\n      reliable, volatile, shared ownership, liveliness automatic\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("cannot match: DURABILITY: the reader asks transient_local, the writer offers volatile"),
            std::string::npos)
      << r.out;
  const CmdResult none = argus_cmd(d.id(), {"topic", "info", "nobody/here", "--wait", "1"});
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("no writer or reader of 'nobody/here'"), std::string::npos) << none.err;
}

TEST(TopicToolsNoWriter, EchoOfAnAbsentTopicFailsClearly) {
  DomainLease d;
  const CmdResult r = argus_cmd(d.id(), {"topic", "echo", "nobody/here", "--wait", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no writer of 'nobody/here' appeared"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace argus::test
