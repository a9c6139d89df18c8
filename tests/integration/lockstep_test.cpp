// Lockstep replay and playback control, over real DDS between real processes:
//   - replaying one recording twice through a consuming service, in lockstep, gives
//     byte-identical output recordings (`argus bag diff` exit 0), even with a slow consumer;
//   - the same replay in real time through the same slow consumer loses frames (so the
//     determinism test above can fail, and shows why lockstep exists);
//   - a lockstep service that does not exist stops the replay with an error naming it;
//   - start paused, step N, resume.
// The consumer is tests/stand_in/image_transform.cpp until the real services join this test.

#include <gtest/gtest.h>
#include <signal.h>

#include <thread>

#include "common/dds/qos_profiles.hpp"
#include "common/dds/raw_type.hpp"
#include "common/dds/topics.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

constexpr int kFrames = 30;
constexpr const char* kOutputTopic = "test/transformed";

/// One recording of a camera, shared by the tests of this file (made once).
const std::string& camera_recording(std::string* topic_out) {
  static const std::string topic = unique_name("lockstep") + "/image";
  static const std::string file = [] {
    const std::string f = temp_dir() + "/camera.mcap";
    record_camera(f, topic, kFrames);
    return f;
  }();
  *topic_out = topic;
  return file;
}

struct PipelineRun {
  std::string output;  // recording of the consumer's output
  int play_exit = -1;
  std::string play_out, play_err, transform_err;
};

/// argus-play INPUT -> argus-test-transform -> argus-record OUTPUT, on a fresh domain.
PipelineRun run_pipeline(const std::string& input, const std::string& topic, bool lockstep,
                         const std::vector<std::string>& play_args, int work_ms) {
  PipelineRun r;
  DomainLease d;
  const std::string out_topic = kOutputTopic;  // each run has a domain of its own
  r.output = temp_dir() + "/out.mcap";
  Process rec(binary_path("argus-record"), {"--domain", d.str(), "-o", r.output, "--topics", out_topic});
  EXPECT_TRUE(eventually([&] { return rec.err().find("recording to") != std::string::npos; }, 20s)) << rec.err();
  std::vector<std::string> targs{"--domain", d.str(), "--name", "transform", "--input", topic,
                                 "--output", out_topic, "--work-ms", std::to_string(work_ms)};
  if (lockstep) targs.push_back("--lockstep");
  Process transform(binary_path("argus-test-transform"), targs);
  // The recorder makes its reader when it sees the transform's (volatile) writer: play must not
  // start before, or the first outputs go out before the recorder listens.
  EXPECT_TRUE(eventually([&] { return rec.err().find("recording '" + out_topic + "'") != std::string::npos; }, 30s))
      << rec.err() << transform.err();
  std::vector<std::string> pargs{input, "--domain", d.str(), "--topics", topic, "--delay", "1"};
  if (lockstep) {
    pargs.insert(pargs.end(), {"--lockstep", "transform"});
  }
  pargs.insert(pargs.end(), play_args.begin(), play_args.end());
  Process play(binary_path("argus-play"), pargs);
  const auto code = play.wait(120s);
  r.play_exit = code ? *code : -1;
  r.play_out = play.out();
  r.play_err = play.err();
  // Without lockstep nothing says when the consumer is done: give it time to drain.
  std::this_thread::sleep_for(lockstep ? 300ms : 1500ms);
  transform.signal(SIGINT);
  EXPECT_EQ(transform.wait(20s), 0) << transform.err();
  r.transform_err = transform.err();
  rec.signal(SIGINT);
  EXPECT_EQ(rec.wait(30s), 0) << rec.err();
  return r;
}

int bag_diff(const std::string& a, const std::string& b, std::string* report) {
  Process diff(binary_path("argus"), {"bag", "diff", a, b});
  const auto code = diff.wait(60s);
  *report = diff.out() + diff.err();
  return code ? *code : -1;
}

TEST(Lockstep, ReplayingTwiceThroughASlowServiceGivesIdenticalOutputs) {
  std::string topic;
  const std::string& input = camera_recording(&topic);
  // 15 ms of work per frame; recorded at 30 Hz, so the consumer could keep up in real time:
  // lockstep must be right anyway, and must not wait for the recorded timing.
  const PipelineRun a = run_pipeline(input, topic, true, {}, 15);
  ASSERT_EQ(a.play_exit, 0) << a.play_err << a.play_out;
  EXPECT_NE(a.play_out.find("lockstep: " + std::to_string(kFrames) + " step reports"), std::string::npos)
      << a.play_out;
  const PipelineRun b = run_pipeline(input, topic, true, {}, 0);
  ASSERT_EQ(b.play_exit, 0) << b.play_err << b.play_out;
  EXPECT_EQ(recorded_payloads(a.output, kOutputTopic).size(), static_cast<size_t>(kFrames));
  std::string report;
  EXPECT_EQ(bag_diff(a.output, b.output, &report), 0) << report;
}

TEST(Lockstep, RealTimeReplayThroughASlowServiceLosesFrames) {
  // The control experiment: 4x speed (120 Hz) into a consumer that needs 40 ms a frame and
  // keeps only the latest frames. It drops, so its output differs from the lockstep one.
  std::string topic;
  const std::string& input = camera_recording(&topic);
  const PipelineRun slow = run_pipeline(input, topic, false, {"--rate", "4"}, 40);
  ASSERT_EQ(slow.play_exit, 0) << slow.play_err;
  const PipelineRun exact = run_pipeline(input, topic, true, {}, 0);
  ASSERT_EQ(exact.play_exit, 0) << exact.play_err;
  EXPECT_LT(recorded_payloads(slow.output, kOutputTopic).size(), static_cast<size_t>(kFrames))
      << slow.transform_err;
  std::string report;
  EXPECT_EQ(bag_diff(slow.output, exact.output, &report), 1) << report;
}

TEST(Lockstep, UnknownServiceStopsTheReplayWithItsName) {
  std::string topic;
  const std::string& input = camera_recording(&topic);
  DomainLease d;
  Process play(binary_path("argus-play"), {input, "--domain", d.str(), "--delay", "0",
                                           "--lockstep", "no_such_service", "--lockstep-timeout", "1"});
  EXPECT_EQ(play.wait(30s), 1) << play.err();
  EXPECT_NE(play.err().find("lockstep service 'no_such_service' never reported READY"), std::string::npos)
      << play.err();
}

TEST(PlaybackControl, StartPausedStepsThenResumes) {
  std::string topic;
  const std::string& input = camera_recording(&topic);
  DomainLease d;
  dds::ParticipantOptions po;
  po.domain_id = d.id();
  po.name = "test";
  dds::Participant participant(po);
  dds::RawReader reader(participant, topic, type_names::kImage, qos::kLossless, dds::ReaderOptions{64});
  Process play(binary_path("argus-play"), {input, "--domain", d.str(), "--delay", "0.5", "--start-paused"});
  ASSERT_TRUE(reader.wait_for_matched(1, 20s));
  ASSERT_TRUE(eventually([&] { return play.err().find("paused: type") != std::string::npos; }, 20s)) << play.err();
  std::this_thread::sleep_for(500ms);
  dds::RawSample s;
  EXPECT_FALSE(reader.take(s)) << "published while paused";
  play.write_stdin("step 3\n");
  int got = 0;
  const auto take_for = [&](std::chrono::milliseconds t) {
    const auto end = std::chrono::steady_clock::now() + t;
    while (std::chrono::steady_clock::now() < end) {
      if (reader.take(s, nullptr, 20ms)) ++got;
    }
  };
  // The three stepped samples arrive (however loaded the machine), then nothing more.
  ASSERT_TRUE(eventually([&] {
    while (reader.take(s)) ++got;
    return got >= 3;
  }, 20s)) << got << "\n" << play.err();
  take_for(500ms);
  EXPECT_EQ(got, 3) << play.err();
  play.write_stdin("bogus\n");
  play.write_stdin("resume\n");
  ASSERT_TRUE(eventually([&] {
    while (reader.take(s)) ++got;
    return got == kFrames;
  }, 20s)) << got << "\n" << play.err();
  EXPECT_EQ(play.wait(30s), 0) << play.err();
  EXPECT_NE(play.err().find("unknown command 'bogus'"), std::string::npos) << play.err();
}

}  // namespace
}  // namespace argus::test
