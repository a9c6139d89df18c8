// The typed recording reader: log-time order across chunks written out of order within a
// bound, topic and time selection, owners that outlive the reader, stored schemas, damage.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/idl/cdr_json.hpp"
#include "common/record/mcap_writer.hpp"
#include "common/record/recording_reader.hpp"

namespace argus::record {
namespace {
namespace fs = std::filesystem;

// A little-endian CDR sample of `struct A { long x; };`.
std::vector<uint8_t> sample(int32_t x) {
  std::vector<uint8_t> b = {0, 1, 0, 0};
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(static_cast<uint32_t>(x) >> (8 * i)));
  return b;
}

class RecordingReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("argus_reader_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    file_ = (dir_ / "r.mcap").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Two topics; log times arrive out of order by up to 30 ns (as two writers' samples reach a
  // recorder), chunks of about 5 messages: a chunk's range overlaps its neighbours'.
  void write(Compression c = Compression::kZstd) {
    WriterOptions o;
    o.compression = c;
    o.chunk_size = 5 * 40;
    McapWriter w(file_, o);
    const std::string idl = "module m { struct A { long x; }; };";
    const uint16_t s = w.add_schema("m::A", "omgidl", {reinterpret_cast<const uint8_t*>(idl.data()), idl.size()});
    const uint16_t a = w.add_channel(s, "a", "cdr", {{"dds_type", "m::A"}});
    const uint16_t b = w.add_channel(s, "b", "cdr", {{"dds_type", "m::A"}});
    for (int i = 0; i < 60; ++i) {
      const uint64_t t = 1000 + static_cast<uint64_t>(i) * 10 + (i % 4 == 1 ? 30 : 0);
      w.write(i % 2 == 0 ? a : b, static_cast<uint32_t>(i), t, t, sample(i));
    }
    w.close();
  }
  std::vector<RecordedMessage> read_all(ReadOptions o = {}) {
    RecordingReader r(file_, o);
    std::vector<RecordedMessage> out;
    RecordedMessage m;
    while (r.next(m)) out.push_back(m);
    return out;
  }
  fs::path dir_;
  std::string file_;
};

TEST_F(RecordingReaderTest, MessagesComeInLogTimeOrderAcrossOverlappingChunks) {
  write();
  const auto all = read_all();
  ASSERT_EQ(all.size(), 60u);
  for (size_t i = 1; i < all.size(); ++i) EXPECT_LE(all[i - 1].log_time_ns, all[i].log_time_ns) << i;
  // In file order they are not: the reader reordered across chunk borders.
  uint64_t out_of_order_in_file = 0;
  for (int i = 1; i < 60; ++i) {
    const auto t = [](int k) { return 1000 + k * 10 + (k % 4 == 1 ? 30 : 0); };
    if (t(i) < t(i - 1)) ++out_of_order_in_file;
  }
  EXPECT_GT(out_of_order_in_file, 10u);
}

TEST_F(RecordingReaderTest, TopicsAndTimeRangeSelect) {
  write();
  ReadOptions o;
  o.topics = TopicFilter({"b"}, "", "");
  o.start_ns = 1200;
  o.end_ns = 1400;
  const auto sel = read_all(o);
  ASSERT_FALSE(sel.empty());
  for (const auto& m : sel) {
    EXPECT_EQ(m.topic->topic, "b");
    EXPECT_GE(m.log_time_ns, 1200u);
    EXPECT_LT(m.log_time_ns, 1400u);
  }
  size_t expected = 0;
  for (int i = 1; i < 60; i += 2) {
    const uint64_t t = 1000 + static_cast<uint64_t>(i) * 10 + (i % 4 == 1 ? 30 : 0);
    if (t >= 1200 && t < 1400) ++expected;
  }
  EXPECT_EQ(sel.size(), expected);
}

TEST_F(RecordingReaderTest, DecodesWithTheStoredSchemaAndBytesOutliveTheReader) {
  write(Compression::kLz4);
  const auto all = read_all();  // the reader is gone here
  ASSERT_EQ(all.size(), 60u);
  ASSERT_NE(all.front().topic, nullptr);
  // The topics belong to the reader: compare bytes only after it is gone, decode before.
  RecordingReader r(file_);
  RecordedMessage m;
  ASSERT_TRUE(r.next(m));
  ASSERT_TRUE(m.topic->model) << m.topic->schema_problem;
  EXPECT_EQ(m.topic->type, "m::A");
  EXPECT_EQ(idl::cdr_to_json(*m.topic->model, m.data)["x"], 0);
  for (const auto& msg : all) {
    EXPECT_EQ(std::vector<uint8_t>(msg.data.begin(), msg.data.end()), sample(static_cast<int32_t>(msg.sequence)));
  }
}

TEST_F(RecordingReaderTest, ADamagedChunkIsSkippedAndReported) {
  write(Compression::kNone);
  {
    std::fstream f(file_, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(file_) / 3));
    const char junk[8] = {'x', 'x', 'x', 'x', 'x', 'x', 'x', 'x'};
    f.write(junk, sizeof junk);
  }
  RecordingReader r(file_);
  RecordedMessage m;
  uint64_t n = 0, last = 0;
  while (r.next(m)) {
    EXPECT_LE(last, m.log_time_ns);
    last = m.log_time_ns;
    ++n;
  }
  EXPECT_GT(n, 30u);
  EXPECT_LT(n, 60u);
  EXPECT_EQ(r.report().bad_chunks, 1u);
  EXPECT_FALSE(r.report().problems.empty());
}

TEST_F(RecordingReaderTest, ASchemaThatDoesNotParseLeavesTheBytesReadable) {
  {
    McapWriter w(file_, WriterOptions{});
    const std::string idl = "struct { oops";
    const uint16_t s = w.add_schema("m::A", "omgidl", {reinterpret_cast<const uint8_t*>(idl.data()), idl.size()});
    const uint16_t a = w.add_channel(s, "a", "cdr", {{"dds_type", "m::A"}});
    w.write(a, 0, 5, 5, sample(7));
    w.close();
  }
  RecordingReader r(file_);
  RecordedMessage m;
  ASSERT_TRUE(r.next(m));
  EXPECT_FALSE(m.topic->model);
  EXPECT_NE(m.topic->schema_problem.find("does not parse"), std::string::npos) << m.topic->schema_problem;
  EXPECT_EQ(m.data.size(), 8u);
  EXPECT_FALSE(r.next(m));
}

}  // namespace
}  // namespace argus::record
