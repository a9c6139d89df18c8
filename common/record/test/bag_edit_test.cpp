// argus bag filter / merge: what is selected is written byte for byte with its schema, channel
// metadata and the file's metadata; merges interleave in log-time order; bad requests are named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "common/core/error.hpp"
#include "common/record/bag_edit.hpp"
#include "common/record/bag_info.hpp"
#include "common/record/recording_reader.hpp"
#include "tests/support/process.hpp"

namespace argus::record {
namespace {
namespace fs = std::filesystem;

std::vector<uint8_t> sample(int32_t x) {
  std::vector<uint8_t> b = {0, 1, 0, 0};
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(static_cast<uint32_t>(x) >> (8 * i)));
  return b;
}

struct Seen {
  std::string topic;
  uint64_t log;
  std::vector<uint8_t> bytes;
  bool operator==(const Seen&) const = default;
};

std::vector<Seen> read(const std::string& file) {
  RecordingReader r(file);
  RecordedMessage m;
  std::vector<Seen> out;
  while (r.next(m)) out.push_back({m.topic->topic, m.log_time_ns, {m.data.begin(), m.data.end()}});
  return out;
}

class BagEditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("argus_bag_edit_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }

  // Topics a and b every 100 ms from t0 for 10 s (a: ids 0, 2, ...; b: 1, 3, ...).
  std::string write(const std::string& name, uint64_t t0, const std::string& type_b = "m::A",
                    const std::string& meta_value = "1",
                    const std::string& idl = "module m { struct A { long x; }; struct B { long y; }; };") {
    const std::string file = path(name);
    McapWriter w(file, WriterOptions{});
    const uint16_t s = w.add_schema("m::A", "omgidl", {reinterpret_cast<const uint8_t*>(idl.data()), idl.size()});
    const uint16_t a = w.add_channel(s, "a", "cdr", {{"dds_type", "m::A"}});
    const uint16_t b = w.add_channel(s, "b", "cdr", {{"dds_type", type_b}});
    for (int i = 0; i < 100; ++i) {
      const uint64_t t = t0 + static_cast<uint64_t>(i) * 100'000'000;
      w.write(i % 2 == 0 ? a : b, static_cast<uint32_t>(i), t, t, sample(i));
    }
    w.add_metadata("argus.recorder", {{"stored.a", meta_value}});
    w.close();
    return file;
  }
  fs::path dir_;
};

TEST_F(BagEditTest, FilterKeepsTheChosenTopicsAndRangeByteForByteWithSchemasAndMetadata) {
  const std::string in = write("in.mcap", 1'000'000'000);
  FilterOptions o;
  o.topics = TopicFilter({"b"}, "", "");
  o.start_s = 2.0;
  o.end_s = 5.0;
  const EditReport r = filter_recording(in, path("out.mcap"), o);
  std::vector<Seen> expected;
  for (const auto& s : read(in)) {
    if (s.topic == "b" && s.log >= 3'000'000'000 && s.log < 6'000'000'000) expected.push_back(s);
  }
  EXPECT_EQ(read(path("out.mcap")), expected);
  EXPECT_EQ(r.total(), expected.size());
  EXPECT_EQ(expected.size(), 15u);
  const BagInfo info = bag_info(path("out.mcap"));
  ASSERT_EQ(info.topics.size(), 1u);
  EXPECT_EQ(info.topics[0].type, "m::A");
  EXPECT_EQ(info.topics[0].schema_encoding, "omgidl");
  EXPECT_TRUE(info.scan.complete);
  // The recorder's counts are the new file's: topic b only, 15 stored.
  EXPECT_EQ(info.scan.metadata.at("argus.recorder").at("stored.b"), "15");
  EXPECT_EQ(info.scan.metadata.at("argus.recorder").count("stored.a"), 0u);
  EXPECT_EQ(info.topics[0].stored, 15);
  RecordingReader check(path("out.mcap"));
  RecordedMessage m;
  ASSERT_TRUE(check.next(m));
  EXPECT_TRUE(m.topic->model) << m.topic->schema_problem;  // the schema still decodes
  EXPECT_EQ(m.topic->channel_metadata.at("dds_type"), "m::A");
}

TEST_F(BagEditTest, FilterNamesWhatIsWrong) {
  const std::string in = write("in.mcap", 1'000'000'000);
  FilterOptions o;
  o.start_s = 12.0;
  try {
    (void)filter_recording(in, path("out.mcap"), o);
    FAIL() << "a start after the end was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("outside the recording (9.900 s long)"), std::string::npos) << e.what();
  }
  o = FilterOptions{};
  o.topics = TopicFilter({"c"}, "", "");
  try {
    (void)filter_recording(in, path("out.mcap"), o);
    FAIL() << "a topic that is not there was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("it has: a, b"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path("out.mcap")));
  EXPECT_THROW((void)filter_recording(in, in, FilterOptions{}), Error);
  EXPECT_EQ(read(in).size(), 100u);  // the input is untouched
}

TEST_F(BagEditTest, MergeInterleavesInLogTimeOrderOneChannelPerTopic) {
  const std::string x = write("x.mcap", 1'000'000'000);
  const std::string y = write("y.mcap", 1'050'000'000, "m::A", "2");
  const EditReport r = merge_recordings({x, y}, path("xy.mcap"));
  const auto merged = read(path("xy.mcap"));
  ASSERT_EQ(merged.size(), 200u);
  EXPECT_EQ(r.total(), 200u);
  for (size_t i = 1; i < merged.size(); ++i) EXPECT_LT(merged[i - 1].log, merged[i].log) << i;
  const BagInfo info = bag_info(path("xy.mcap"));
  ASSERT_EQ(info.topics.size(), 2u);
  EXPECT_EQ(info.topics[0].messages, 100u);
  // The recorder's counts are the merged file's.
  EXPECT_EQ(info.scan.metadata.at("argus.recorder").at("stored.a"), "100");
  EXPECT_EQ(info.topics[0].stored, 100);
}

TEST_F(BagEditTest, MergeRefusesATopicWithTwoTypesOrTwoIdls) {
  const std::string x = write("x.mcap", 1'000'000'000);
  const std::string y = write("y.mcap", 1'000'000'000, "m::B");
  try {
    (void)merge_recordings({x, y}, path("xy.mcap"));
    FAIL() << "two types on one topic were merged";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'b' is m::A in"), std::string::npos) << e.what();
  }
  const std::string z = write("z.mcap", 1'000'000'000, "m::A", "1", "module m { struct A { double x; }; };");
  try {
    (void)merge_recordings({x, z}, path("xz.mcap"));
    FAIL() << "one topic under two IDLs was merged";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has another IDL in"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)merge_recordings({x}, path("xy.mcap")), Error);
}

TEST_F(BagEditTest, TheOfficialReaderReadsWhatFilterAndMergeWrite) {
  ASSERT_TRUE(fs::exists(std::string(ARGUS_MCAP_CHECK_DIR) + "/node_modules/@mcap/core"))
      << "run `npm ci` in tests/mcap_check (deploy/run.sh test does)";
  const std::string x = write("x.mcap", 1'000'000'000);
  const std::string y = write("y.mcap", 1'050'000'000);
  FilterOptions o;
  o.start_s = 1.0;
  o.compression = Compression::kLz4;
  (void)filter_recording(x, path("cut.mcap"), o);
  (void)merge_recordings({x, y}, path("xy.mcap"));
  argus::test::Process node("/usr/bin/node", {std::string(ARGUS_MCAP_CHECK_DIR) + "/check.mjs", path("cut.mcap"),
                                              path("xy.mcap")});
  ASSERT_EQ(node.wait(std::chrono::seconds(60)), 0) << node.out() << node.err();
  EXPECT_NE(node.out().find("\"streamMessages\":90,\"indexedMessages\":90,\"statisticsMessages\":90"),
            std::string::npos) << node.out();
  EXPECT_NE(node.out().find("\"streamMessages\":200,\"indexedMessages\":200,\"statisticsMessages\":200"),
            std::string::npos) << node.out();
}

}  // namespace
}  // namespace argus::record
