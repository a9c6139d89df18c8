// Record a live camera stream, replay it on another domain: the subscriber receives the very
// bytes that were recorded, in order.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <thread>

#include "common/dds/qos_profiles.hpp"
#include "common/dds/raw_type.hpp"
#include "common/dds/topics.hpp"
#include "common/record/bag_edit.hpp"
#include "common/record/mcap_reader.hpp"
#include "common/record/mcap_writer.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST(Replay, SubscriberReceivesTheRecordedBytesInOrder) {
  constexpr int kFrames = 20;
  const std::string topic = unique_name("replay") + "/image";
  const std::string file = temp_dir() + "/cam.mcap";
  record_camera(file, topic, kFrames);
  const auto expected = recorded_payloads(file, topic);
  ASSERT_EQ(expected.size(), static_cast<size_t>(kFrames));

  DomainLease d;
  dds::ParticipantOptions po;
  po.domain_id = d.id();
  po.profiles_file = std::string(ARGUS_SOURCE_DIR) + "/deploy/profiles/argus_default.xml";
  po.name = "test";
  std::vector<dds::RawSample> got;
  {
    dds::Participant participant(po);
    dds::RawReader reader(participant, topic, type_names::kImage, qos::kLosslessHistory,
                          dds::ReaderOptions{64});
    Process play(binary_path("argus-play"), {file, "--domain", d.str(), "--delay", "1", "--rate", "2"});
    dds::RawSample s;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (got.size() < expected.size() && std::chrono::steady_clock::now() < deadline) {
      if (reader.take(s, nullptr, 100ms)) got.push_back(s);
    }
    ASSERT_EQ(play.wait(30s), 0) << play.err();
    EXPECT_NE(play.out().find("published " + std::to_string(kFrames) + " messages of 1 topics"),
              std::string::npos)
        << play.out();
  }
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].bytes, expected[i]) << "message " << i;
}

TEST(Replay, SeveralRecordingsPlayAsOneTimeline) {
  constexpr int kFrames = 20;
  const std::string topic = unique_name("replay_two") + "/image";
  const std::string dir = temp_dir();
  record_camera(dir + "/cam.mcap", topic, kFrames);
  const auto expected = recorded_payloads(dir + "/cam.mcap", topic);
  ASSERT_EQ(expected.size(), static_cast<size_t>(kFrames));
  // The first and the second half of the frames in two files, given in the other order.
  record::FilterOptions first, second;
  first.topics = second.topics = TopicFilter({topic}, "", "");
  record::FilterOptions probe;
  const auto span = record::filter_recording(dir + "/cam.mcap", dir + "/all.mcap", probe);
  const double half_s = static_cast<double>(span.input_last_log_ns - span.input_first_log_ns) * 0.5e-9;
  first.end_s = half_s;
  second.start_s = half_s;
  const auto a = record::filter_recording(dir + "/cam.mcap", dir + "/a.mcap", first);
  const auto b = record::filter_recording(dir + "/cam.mcap", dir + "/b.mcap", second);
  ASSERT_EQ(a.total() + b.total(), static_cast<uint64_t>(kFrames));
  ASSERT_GT(a.total(), 3u);
  ASSERT_GT(b.total(), 3u);

  DomainLease d;
  dds::ParticipantOptions po;
  po.domain_id = d.id();
  po.name = "test";
  std::vector<dds::RawSample> got;
  {
    dds::Participant participant(po);
    dds::RawReader reader(participant, topic, type_names::kImage, qos::kLosslessHistory, dds::ReaderOptions{64});
    Process play(binary_path("argus-play"), {dir + "/b.mcap", dir + "/a.mcap", "--domain", d.str(), "--delay", "1",
                                             "--fast"});
    dds::RawSample s;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (got.size() < expected.size() && std::chrono::steady_clock::now() < deadline) {
      if (reader.take(s, nullptr, 100ms)) got.push_back(s);
    }
    ASSERT_EQ(play.wait(30s), 0) << play.err();
  }
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].bytes, expected[i]) << "message " << i;
}

// A recording whose log times go back (written by another tool, or by argus before its log
// times stopped following the wall clock): argus-play rebases its pacing at the step and goes
// on at the recorded rate, instead of publishing everything after the step at once.
TEST(Replay, ARecordedTimeThatGoesBackIsPacedOnNotBurst) {
  constexpr int kFrames = 40, kStepAt = 20;
  constexpr uint64_t kBack = 30'000'000'000;  // 30 s
  const std::string topic = unique_name("replay_step") + "/image";
  const std::string dir = temp_dir();
  record_camera(dir + "/cam.mcap", topic, kFrames);

  // The same recording with the log times from message kStepAt on 30 s earlier.
  const std::string stepped = dir + "/stepped.mcap";
  std::vector<uint64_t> log_times;
  {
    record::McapWriter w(stepped, record::WriterOptions{});
    std::map<uint16_t, uint16_t> schema_ids, channel_ids;
    record::ScanVisitor v;
    v.on_schema = [&](const record::SchemaRecord& sc) {
      schema_ids[sc.id] = w.add_schema(sc.name, sc.encoding, sc.data);
    };
    v.on_channel = [&](const record::ChannelRecord& c) {
      channel_ids[c.id] = w.add_channel(schema_ids.at(c.schema_id), c.topic, c.message_encoding, c.metadata);
    };
    v.on_message = [&](const record::MessageView& m) {
      const bool after = log_times.size() >= static_cast<size_t>(kStepAt);
      log_times.push_back(after ? m.log_time_ns - kBack : m.log_time_ns);
      w.write(channel_ids.at(m.channel_id), m.sequence, log_times.back(), m.publish_time_ns, m.data);
    };
    ASSERT_TRUE(record::scan_mcap(dir + "/cam.mcap", v).complete);
    w.close();
  }
  ASSERT_EQ(log_times.size(), static_cast<size_t>(kFrames));
  const double recorded_after_s = static_cast<double>(log_times.back() - log_times[kStepAt]) * 1e-9;

  DomainLease d;
  dds::ParticipantOptions po;
  po.domain_id = d.id();
  po.profiles_file = std::string(ARGUS_SOURCE_DIR) + "/deploy/profiles/argus_default.xml";
  po.name = "test";
  std::vector<std::chrono::steady_clock::time_point> arrivals;
  {
    dds::Participant participant(po);
    dds::RawReader reader(participant, topic, type_names::kImage, qos::kLosslessHistory,
                          dds::ReaderOptions{64});
    Process play(binary_path("argus-play"), {stepped, "--domain", d.str(), "--delay", "1"});
    dds::RawSample s;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (arrivals.size() < static_cast<size_t>(kFrames) && std::chrono::steady_clock::now() < deadline) {
      if (reader.take(s, nullptr, 100ms)) arrivals.push_back(std::chrono::steady_clock::now());
    }
    ASSERT_EQ(play.wait(30s), 0) << play.err();
    EXPECT_NE(play.out().find("the recorded time went back 1 times"), std::string::npos) << play.out();
  }
  ASSERT_EQ(arrivals.size(), static_cast<size_t>(kFrames));
  const auto seconds = [](auto dt) { return std::chrono::duration<double>(dt).count(); };
  // Paced on: the messages after the step take about as long as they did when recorded
  // (a burst would deliver them within a few tens of milliseconds) ...
  EXPECT_GT(seconds(arrivals.back() - arrivals[kStepAt]), 0.6 * recorded_after_s)
      << "recorded " << recorded_after_s << " s after the step";
  // ... and nothing waits for the 30 s the recorded time went back.
  EXPECT_LT(seconds(arrivals[kStepAt] - arrivals[kStepAt - 1]), 1.0);
}

TEST(Replay, MissingRecordingIsAUsageError) {
  Process play(binary_path("argus-play"), {"/nonexistent/run.mcap"});
  EXPECT_EQ(play.wait(30s), 2);
  EXPECT_NE(play.err().find("run.mcap' cannot be opened"), std::string::npos) << play.err();
}

}  // namespace
}  // namespace argus::test
