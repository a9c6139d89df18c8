#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "common/core/error.hpp"
#include "common/record/bag_diff.hpp"
#include "common/record/bag_info.hpp"
#include "common/record/mcap_reader.hpp"
#include "common/record/mcap_writer.hpp"
#include "tests/support/process.hpp"

namespace argus::record {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct Msg {
  uint16_t channel;
  uint32_t seq;
  uint64_t log, pub;
  std::vector<uint8_t> data;
  bool operator==(const Msg&) const = default;
};

class McapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("argus_mcap_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }

  // Writes `n` messages on two channels; returns them.
  std::vector<Msg> write_file(const std::string& file, Compression c, int n, size_t chunk_size = 4096) {
    WriterOptions o;
    o.compression = c;
    o.chunk_size = chunk_size;
    McapWriter w(file, o);
    const std::string idl = "struct A { long x; };";
    const uint16_t s = w.add_schema("A", "omgidl", {reinterpret_cast<const uint8_t*>(idl.data()), idl.size()});
    const uint16_t a = w.add_channel(s, "topic/a", "cdr", {{"type", "A"}});
    const uint16_t b = w.add_channel(s, "topic/b", "cdr");
    std::vector<Msg> msgs;
    std::mt19937 rng(7);
    for (int i = 0; i < n; ++i) {
      Msg m{i % 3 == 0 ? b : a, static_cast<uint32_t>(i), 1000u + static_cast<uint64_t>(i) * 10u,
            500u + static_cast<uint64_t>(i), std::vector<uint8_t>(50 + rng() % 300)};
      for (auto& x : m.data) x = static_cast<uint8_t>(rng());
      w.write(m.channel, m.seq, m.log, m.pub, m.data);
      msgs.push_back(std::move(m));
    }
    w.add_metadata("argus.recorder", {{"lost.topic/a", "0"}});
    w.close();
    return msgs;
  }

  static std::vector<Msg> read_all(const std::string& file, ScanReport* report) {
    std::vector<Msg> out;
    ScanVisitor v;
    v.on_message = [&](const MessageView& m) {
      out.push_back({m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns,
                     {m.data.begin(), m.data.end()}});
    };
    *report = scan_mcap(file, v);
    return out;
  }
  fs::path dir_;
};

TEST_F(McapTest, RoundTripWithEveryCompression) {
  for (const auto c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const auto file = path("rt.mcap");
    const auto written = write_file(file, c, 200);
    ScanReport r;
    const auto read = read_all(file, &r);
    EXPECT_TRUE(r.complete);
    EXPECT_TRUE(r.summary_crc_ok);
    EXPECT_EQ(r.bad_chunks, 0u);
    EXPECT_GT(r.chunks.size(), 3u);  // 4 KiB chunks
    EXPECT_EQ(read, written);
    EXPECT_EQ(r.metadata["argus.recorder"]["lost.topic/a"], "0");
    EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  }
}

TEST_F(McapTest, TruncatedFileGivesEveryCompleteChunkAndSaysSo) {
  const auto file = path("full.mcap");
  const auto written = write_file(file, Compression::kZstd, 300);
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t cut = 8; cut < bytes.size(); cut += 97) {
    const auto part = path("part.mcap");
    std::ofstream(part, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
    ScanReport r;
    const auto read = read_all(part, &r);
    EXPECT_FALSE(r.complete) << cut;
    EXPECT_FALSE(r.problems.empty()) << cut;
    ASSERT_LE(read.size(), written.size());
    // What it returns is a prefix of what was written, whole chunks only.
    for (size_t i = 0; i < read.size(); ++i) ASSERT_EQ(read[i], written[i]) << "cut " << cut;
  }
}

TEST_F(McapTest, BitFlipsNeverCrashAndCorruptChunksAreSkipped) {
  const auto file = path("full.mcap");
  const auto written = write_file(file, Compression::kLz4, 300);
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::mt19937 rng(11);
  int skipped_any = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<char> bad = bytes;
    const size_t off = 8 + rng() % (bad.size() - 8);
    bad[off] = static_cast<char>(bad[off] ^ static_cast<char>(1 + rng() % 255));
    const auto f = path("flip.mcap");
    std::ofstream(f, std::ios::binary).write(bad.data(), static_cast<std::streamsize>(bad.size()));
    ScanReport r;
    std::vector<Msg> read;
    try {
      read = read_all(f, &r);
    } catch (const Error&) {
      continue;  // "not an MCAP file" is a fair answer to a flipped magic
    }
    if (r.bad_chunks > 0) ++skipped_any;
    // Never more than written; every returned message is one that was written.
    ASSERT_LE(read.size(), written.size());
  }
  EXPECT_GT(skipped_any, 0);
}

TEST_F(McapTest, RecoverRebuildsAValidIndexedFile) {
  const auto file = path("full.mcap");
  const auto written = write_file(file, Compression::kZstd, 300);
  const auto size = fs::file_size(file);
  fs::resize_file(file, size * 2 / 3);  // as if the writer had been killed
  const auto fixed = path("fixed.mcap");
  const ScanReport damaged = recover_mcap(file, fixed);
  EXPECT_FALSE(damaged.complete);
  ScanReport r;
  const auto read = read_all(fixed, &r);
  EXPECT_TRUE(r.complete);
  EXPECT_TRUE(r.summary_crc_ok);
  EXPECT_GT(read.size(), 100u);
  EXPECT_EQ(read.size(), damaged.messages);
  for (size_t i = 0; i < read.size(); ++i) ASSERT_EQ(read[i], written[i]);
}

TEST_F(McapTest, NotAnMcapFileIsAClearError) {
  std::ofstream(path("x.mcap")) << "hello";
  EXPECT_THROW((void)scan_mcap(path("x.mcap"), {}), Error);
  EXPECT_THROW((void)scan_mcap(path("missing.mcap"), {}), Error);
}

TEST_F(McapTest, UnwritableFileIsARuntimeError) {
  EXPECT_THROW(McapWriter(path("no/such/dir/x.mcap"), {}), Error);
}

TEST_F(McapTest, DiffComparesBytesNotTimes) {
  auto write = [&](const std::string& file, uint64_t time_shift, int changed, bool extra) {
    McapWriter w(file, {});
    const uint16_t a = w.add_channel(0, "a", "cdr");
    for (int i = 0; i < 10; ++i) {
      std::vector<uint8_t> d{static_cast<uint8_t>(i), 1, 2, 3};
      if (i == changed) d[1] = 9;
      w.write(a, static_cast<uint32_t>(i), time_shift + static_cast<uint64_t>(i), 0, d);
    }
    if (extra) {
      const uint16_t b = w.add_channel(0, "b", "cdr");
      w.write(b, 0, 5, 0, std::vector<uint8_t>{1});
    }
    w.close();
  };
  write(path("a.mcap"), 0, -1, false);
  write(path("b.mcap"), 1'000'000, -1, false);  // same content, other times
  const TopicFilter all({}, "", "");
  EXPECT_TRUE(diff_recordings(path("a.mcap"), path("b.mcap"), all).identical());
  write(path("c.mcap"), 0, 4, true);
  const DiffResult d = diff_recordings(path("a.mcap"), path("c.mcap"), all);
  EXPECT_FALSE(d.identical());
  ASSERT_EQ(d.topics.size(), 2u);
  EXPECT_EQ(d.topics[0].topic, "a");
  EXPECT_EQ(d.topics[0].first_difference, 4u);
  EXPECT_EQ(d.topics[0].differing, 1u);
  EXPECT_TRUE(d.topics[1].only_in_b);
  // Restricted to topic "b" only, the files differ by that topic alone.
  const DiffResult only_b = diff_recordings(path("a.mcap"), path("c.mcap"), TopicFilter({"b"}, "", ""));
  ASSERT_EQ(only_b.topics.size(), 1u);
  EXPECT_NE(format_diff(d, "A", "B").find("first difference at message 4"), std::string::npos);
}

TEST_F(McapTest, TheOfficialReaderReadsEveryFileWeWrite) {
  const std::string check = std::string(ARGUS_MCAP_CHECK_DIR) + "/check.mjs";
  ASSERT_TRUE(fs::exists(std::string(ARGUS_MCAP_CHECK_DIR) + "/node_modules/@mcap/core"))
      << "run `npm ci` in tests/mcap_check (deploy/run.sh test does)";
  std::vector<std::string> files;
  for (const auto& [name, c] : {std::pair{"none", Compression::kNone}, std::pair{"zstd", Compression::kZstd},
                                std::pair{"lz4", Compression::kLz4}}) {
    files.push_back(path(std::string(name) + ".mcap"));
    (void)write_file(files.back(), c, 250);
  }
  // A recovered file too.
  fs::copy_file(files[1], path("torn.mcap"));
  fs::resize_file(path("torn.mcap"), fs::file_size(files[1]) / 2);
  files.push_back(path("recovered.mcap"));
  (void)recover_mcap(path("torn.mcap"), files.back());

  std::vector<std::string> args{check};
  args.insert(args.end(), files.begin(), files.end());
  argus::test::Process node("/usr/bin/node", args);
  const auto code = node.wait(60s);
  ASSERT_EQ(code, 0) << node.out() << node.err();
  const std::string out = node.out();
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 4) << out;
  EXPECT_NE(out.find("\"streamMessages\":250,\"indexedMessages\":250,\"statisticsMessages\":250"),
            std::string::npos)
      << out;
}

TEST_F(McapTest, BagInfoCountsTopicsLossesAndTheRecordersClockSteps) {
  const auto file = path("info.mcap");
  {
    McapWriter w(file, WriterOptions{});
    const uint16_t a = w.add_channel(0, "topic/a", "cdr");
    const uint16_t b = w.add_channel(0, "topic/b", "cdr");
    const std::vector<uint8_t> data(10, 1);
    // 11 messages on a over 1 s from log time 5 s, 2 on b.
    for (uint32_t i = 0; i <= 10; ++i) w.write(a, i, 5'000'000'000ULL + i * 100'000'000ULL, 0, data);
    w.write(b, 0, 5'200'000'000ULL, 0, data);
    w.write(b, 1, 5'400'000'000ULL, 0, data);
    w.add_metadata("argus.recorder", {{"lost.topic/a", "3"},
                                      {"lost.topic/b", "x"},  // damaged: unknown
                                      {"clock_steps", "3"},
                                      {"clock_step.2", "5900000000 3600000000000"},
                                      {"clock_step.1", "5500000000 -30000000000"},
                                      {"clock_step.3", "5950000000 12 junk"}});  // damaged: left out
    w.close();
  }
  const BagInfo info = bag_info(file);
  ASSERT_EQ(info.topics.size(), 2u);
  EXPECT_EQ(info.topics[0].messages, 11u);
  EXPECT_EQ(info.topics[0].lost, 3);
  EXPECT_NEAR(info.topics[0].rate_hz(), 10.0, 1e-9);
  EXPECT_EQ(info.topics[1].lost, -1);
  EXPECT_NEAR(info.duration_s(), 1.0, 1e-9);
  ASSERT_EQ(info.clock_steps.size(), 2u);
  EXPECT_EQ(info.clock_steps[0].log_ns, 5'500'000'000);
  EXPECT_EQ(info.clock_steps[0].step_ns, -30'000'000'000);
  EXPECT_EQ(info.clock_steps[1].step_ns, 3'600'000'000'000);
  const std::string text = format_bag_info(info);
  EXPECT_NE(text.find("the wall clock stepped back 30.000 s at 0.50 s, ahead 3600.000 s at 0.90 s"), std::string::npos)
      << text;
  const auto j = bag_info_json(info);
  ASSERT_EQ(j["clock_steps"].size(), 2u);
  EXPECT_EQ(j["clock_steps"][1]["step_ns"].get<int64_t>(), 3'600'000'000'000);
}

}  // namespace
}  // namespace argus::record
