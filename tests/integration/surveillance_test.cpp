// The surveillance tracker (seed 001 §2.1) end to end over real DDS between real processes:
//   - opencv-doc's vtest.avi through argus-camera and argus-surveillance
//     (deploy/surveillance_vtest): every frame is tracked, walkers keep their ids, nothing
//     crashes over the whole file, and `argus report tracks` draws the tracks and the ground;
//   - the recorded camera stream replayed twice in lockstep through the tracker gives
//     byte-identical track lists and zone events (determinism);
//   - a frame the tracker cannot read is counted and skipped, and the service goes on.
// Skipped when opencv-doc is not installed.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <regex>
#include <thread>

#include "argus/msg/sensorPubSubTypes.h"
#include "argus/msg/surveillancePubSubTypes.h"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "tests/support/process.hpp"
#include "tests/support/recording.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kScenario = std::string(ARGUS_SOURCE_DIR) + "/deploy/surveillance_vtest";
const std::string kVideo = std::string(OPENCV_DATA_DIR) + "/vtest.avi";
// The live runs' camera rate: real time, so a sanitizer's slowdown must not outrun the tracker.
constexpr double kVtestRateHz = 20.0 / kSanitizerSlowdown;

struct VtestRun {
  std::string recording, output;
  int exit = -1;
};

// The scenario as README documents it, at `rate_hz` and for at most `frames` frames (0: all).
VtestRun run_scenario(double rate_hz, int frames) {
  VtestRun r;
  std::vector<std::string> args{"--arg", "camera_vtest=--set", "--arg", "camera_vtest=rate_hz=" + std::to_string(rate_hz)};
  if (frames > 0) {
    args.insert(args.end(), {"--arg", "camera_vtest=--set", "--arg", "camera_vtest=max_frames=" + std::to_string(frames)});
  }
  Scenario s(kScenario + "/launch.pbtxt", args);
  r.exit = s.wait_exit(240s).value_or(-1);
  r.output = s.output();
  s.expect_clean();
  r.recording = find_file(s.run_dir(), "surveillance_vtest.mcap");
  return r;
}

TEST(SurveillanceVtest, TheWholeVideoOverDdsGivesPersistentTracksAndAReport) {
  if (!fs::exists(kVideo)) GTEST_SKIP() << kVideo << " not found (install opencv-doc)";
  // 795 frames at 20 Hz instead of the video's 10: 40 s; the tracker keeps up (< 2 ms a frame
  // here, about 40 ms in a sanitizer build, more under ThreadSanitizer: a third of the rate there).
  const VtestRun run = run_scenario(kVtestRateHz, 0);
  ASSERT_EQ(run.exit, 0) << run.output;
  ASSERT_FALSE(run.recording.empty()) << run.output;
  EXPECT_NE(run.output.find("argus-surveillance: 795 frames tracked"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(", 0 bad frames"), std::string::npos) << run.output;

  const std::string dir = temp_dir();
  const std::string sheet = dir + "/tracks.png";
  Process report(binary_path("argus"), {"report", "tracks", run.recording, "-o", sheet, "--config",
                                        kScenario + "/surveillance.pbtxt"});
  ASSERT_EQ(report.wait(120s), 0) << report.err();
  const std::string text = report.out();
  SCOPED_TRACE(text);
  EXPECT_EQ(report_value(text, "frames"), 795);             // a TrackList for every frame
  EXPECT_EQ(text.find("frame_gaps"), std::string::npos);
  EXPECT_GE(report_value(text, "max_confirmed_at_once"), 3);  // several walkers at once
  EXPECT_GE(report_value(text, "long_lived_ids"), 5);         // ids persist for >= 30 frames (3 s of video)
  EXPECT_GT(report_value(text, "mean_confirmed_frames_per_id"), 10);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(longest_track: id \d+, frames \d+-\d+ \((\d+) frames\))")));
  EXPECT_GE(std::stol(m[1]), 100);
  EXPECT_GE(report_value(text, "intrusions"), 1);  // walkers cross the "centre" area of the config
  EXPECT_TRUE(fs::exists(sheet) && fs::file_size(sheet) > 100000) << sheet;
  const std::string ground = dir + "/tracks_ground.png";
  EXPECT_TRUE(fs::exists(ground) && fs::file_size(ground) > 10000) << ground;

  // The same report as a video of every frame.
  const std::string video = dir + "/tracks.avi";
  Process as_video(binary_path("argus"), {"report", "tracks", run.recording, "-o", video, "--ground-plot",
                                          dir + "/g2.png"});
  ASSERT_EQ(as_video.wait(180s), 0) << as_video.err();
  EXPECT_NE(as_video.out().find("video: " + video + " (795 frames)"), std::string::npos) << as_video.out();
}

// argus-play RECORDING --lockstep surveillance -> argus-surveillance -> argus-record.
std::string replay_through_tracker(const std::string& recording) {
  DomainLease d;
  const std::string out = temp_dir() + "/tracks_" + std::to_string(d.id()) + ".mcap";
  Process rec(binary_path("argus-record"), {"--domain", d.str(), "-o", out, "--topics", topics::kSurveillanceTracks,
                                            topics::kSurveillanceZoneEvent});
  EXPECT_TRUE(eventually([&] { return rec.err().find("recording to") != std::string::npos; }, 20s)) << rec.err();
  Process tracker(binary_path("argus-surveillance"),
                  {"--config", kScenario + "/surveillance.pbtxt", "--domain", d.str(), "--set", "dds.time_mode=LOCKSTEP"});
  // The recorder makes its readers when it sees the tracker's writers, and those are volatile:
  // play must not start before, or the first track lists go out before the recorder listens.
  EXPECT_TRUE(eventually(
      [&] {
        return rec.err().find(std::string("recording '") + topics::kSurveillanceTracks + "'") != std::string::npos &&
               rec.err().find(std::string("recording '") + topics::kSurveillanceZoneEvent + "'") != std::string::npos;
      },
      30s))
      << rec.err() << tracker.err();
  Process play(binary_path("argus-play"), {recording, "--domain", d.str(), "--topics", topics::kCameraImage,
                                           "--lockstep", "surveillance", "--delay", "1"});
  EXPECT_EQ(play.wait(180s), 0) << play.err() << tracker.err();
  tracker.signal(SIGINT);
  EXPECT_EQ(tracker.wait(30s), 0) << tracker.err();
  rec.signal(SIGINT);
  EXPECT_EQ(rec.wait(30s), 0) << rec.err();
  return out;
}

TEST(SurveillanceReplay, ReplayingARecordedCameraTwiceGivesIdenticalTracks) {
  if (!fs::exists(kVideo)) GTEST_SKIP() << kVideo << " not found (install opencv-doc)";
  const VtestRun run = run_scenario(kVtestRateHz, 300);
  ASSERT_EQ(run.exit, 0) << run.output;
  ASSERT_FALSE(run.recording.empty()) << run.output;
  const std::string a = replay_through_tracker(run.recording);
  const std::string b = replay_through_tracker(run.recording);
  const auto ta = recorded_payloads(a, topics::kSurveillanceTracks);
  const auto tb = recorded_payloads(b, topics::kSurveillanceTracks);
  EXPECT_EQ(ta.size(), 300u);  // lockstep: every replayed frame answered
  EXPECT_TRUE(ta == tb) << "track lists differ between two replays (" << ta.size() << " vs " << tb.size() << ")";
  const auto ea = recorded_payloads(a, topics::kSurveillanceZoneEvent);
  EXPECT_TRUE(ea == recorded_payloads(b, topics::kSurveillanceZoneEvent));
  // And the live run's own tracks are the replayed ones: lockstep loses nothing that the live
  // lossless pipeline kept.
  EXPECT_TRUE(ta == recorded_payloads(run.recording, topics::kSurveillanceTracks));
}

TEST(SurveillanceNode, AnUnreadableFrameIsCountedAndSkipped) {
  DomainLease d;
  Process tracker(binary_path("argus-surveillance"), {"--domain", d.str(), "--set", "image_qos_profile=lossless"});
  ASSERT_TRUE(eventually([&] { return tracker.err().find("tracking 'camera/image'") != std::string::npos; }, 20s))
      << tracker.err();
  {
    dds::ParticipantOptions po;
    po.domain_id = d.id();
    po.profiles_file = std::string(ARGUS_SOURCE_DIR) + "/deploy/profiles/argus_default.xml";
    po.name = "test";
    dds::Participant participant(po);
    dds::Writer<msg::ImagePubSubType> images(participant, topics::kCameraImage, qos::kLossless);
    dds::Reader<msg::TrackListPubSubType> tracks(participant, topics::kSurveillanceTracks, qos::kStateStream,
                                                 dds::ReaderOptions{16});
    ASSERT_TRUE(images.wait_for_matched(1, 20s));
    ASSERT_TRUE(tracks.wait_for_matched(1, 20s));
    msg::Image bad;  // says 64x48 bgr8 but carries 10 bytes
    bad.width_px(64);
    bad.height_px(48);
    bad.step_bytes(64 * 3);
    bad.encoding("bgr8");
    bad.data().assign(10, 7);
    bad.header().stamp_ns(1'000'000'000);
    ASSERT_TRUE(images.write(bad));
    msg::Image good = bad;  // then two real frames
    good.data().assign(64 * 48 * 3, 100);
    good.header().stamp_ns(2'000'000'000);
    ASSERT_TRUE(images.write(good));
    good.header().stamp_ns(3'000'000'000);
    ASSERT_TRUE(images.write(good));
    msg::TrackList list;
    std::vector<int64_t> stamps;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (stamps.size() < 2 && std::chrono::steady_clock::now() < deadline) {
      if (tracks.take(list, nullptr, 100ms)) stamps.push_back(list.header().stamp_ns());
    }
    EXPECT_EQ(stamps, (std::vector<int64_t>{2'000'000'000, 3'000'000'000}));
  }
  tracker.signal(SIGINT);
  EXPECT_EQ(tracker.wait(30s), 0) << tracker.err();
  EXPECT_NE(tracker.err().find("frame 0 skipped"), std::string::npos) << tracker.err();
  EXPECT_NE(tracker.out().find("2 frames tracked"), std::string::npos) << tracker.out();
  EXPECT_NE(tracker.out().find("1 bad frames"), std::string::npos) << tracker.out();
}

}  // namespace
}  // namespace argus::test
