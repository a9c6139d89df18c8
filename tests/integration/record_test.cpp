// Recording live streams: argus launch --record, the official reader on the result, content
// identical to what a live subscriber saw, and recovery after kill -9 of the recorder.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <regex>
#include <set>
#include <thread>

#include "argus/msg/sensorPubSubTypes.h"
#include "common/core/checksum.hpp"
#include "common/core/time.hpp"
#include "common/record/bag_info.hpp"
#include "common/record/mcap_reader.hpp"
#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct Recorded {
  uint64_t seq;
  uint64_t fnv;
  uint64_t log_ns;
};

// Image messages of `topic` in a recording, decoded with the generated type.
std::vector<Recorded> recorded_images(const std::string& file, const std::string& topic,
                                      record::ScanReport* report) {
  std::map<uint16_t, std::string> topics;
  std::vector<Recorded> out;
  record::ScanVisitor v;
  v.on_channel = [&](const record::ChannelRecord& c) { topics[c.id] = c.topic; };
  v.on_message = [&](const record::MessageView& m) {
    if (topics[m.channel_id] != topic) return;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.data.size()));
    std::copy(m.data.begin(), m.data.end(), payload.data);
    payload.length = static_cast<uint32_t>(m.data.size());
    msg::ImagePubSubType type;
    msg::Image image;
    if (!type.deserialize(&payload, &image)) return;
    out.push_back({image.header().seq(), fnv1a64(image.data()), m.log_time_ns});
  };
  *report = record::scan_mcap(file, v);
  return out;
}

int official_reader(const std::string& file, std::string* out) {
  Process node("/usr/bin/node", {std::string(ARGUS_SOURCE_DIR) + "/tests/mcap_check/check.mjs", file});
  const auto code = node.wait(60s);
  *out = node.out() + node.err();
  return code.value_or(-1);
}

TEST(Record, LaunchWithRecordKeepsEveryFrameAsTheSubscriberSawIt) {
  constexpr int kFrames = 45;
  const std::string topic = unique_name("rec") + "/image";
  const std::string manifest =
      "process {\n"
      "  name: \"camera\"\n"
      "  binary: \"argus-camera\"\n"
      "  args: [\"--topic\", \"" + topic + "\", \"--rate\", \"30\", \"--frames\", \"" +
      std::to_string(kFrames) + "\", \"--wait-subscribers\", \"2\"]\n"
      "  required: false\n"
      "}\n"
      "process {\n"
      "  name: \"probe\"\n"
      "  binary: \"argus-image-probe\"\n"
      "  args: [\"--topic\", \"" + topic + "\", \"--count\", \"" + std::to_string(kFrames) + "\"]\n"
      "  ends_run: true\n"
      "}\n";
  const std::string file = fs::path(write_temp_file("placeholder", "")).parent_path() / "run.mcap";
  Scenario s(write_temp_file("launch.pbtxt", manifest), {"--record", file});
  const auto code = s.wait_exit(90s);
  ASSERT_EQ(code, 0) << s.output();
  EXPECT_NE(s.output().find("recorder ready"), std::string::npos) << s.output();
  s.expect_clean();

  std::string check;
  ASSERT_EQ(official_reader(file, &check), 0) << check;
  const auto j = nlohmann::json::parse(check);
  EXPECT_EQ(j["topics"][topic], kFrames) << check;

  record::ScanReport report;
  const auto images = recorded_images(file, topic, &report);
  EXPECT_TRUE(report.complete);
  ASSERT_EQ(images.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(report.metadata["argus.recorder"]["lost." + topic], "0");
  // Content: the same checksums the live subscriber printed, frame by frame.
  const std::regex line(R"(image seq=(\d+) .* fnv1a=([0-9a-f]{16}))");
  std::map<uint64_t, uint64_t> live;
  const std::string out = s.output();
  for (std::sregex_iterator it(out.begin(), out.end(), line), end; it != end; ++it) {
    live[std::stoull((*it)[1])] = std::stoull((*it)[2], nullptr, 16);
  }
  ASSERT_EQ(live.size(), static_cast<size_t>(kFrames));
  for (const auto& r : images) EXPECT_EQ(live.at(r.seq), r.fnv) << "frame " << r.seq;

  // What `argus bag info` and `argus bag diff` say about it.
  Process info(binary_path("argus"), {"bag", "info", "--json", file});
  ASSERT_EQ(info.wait(30s), 0) << info.err();
  const auto bi = nlohmann::json::parse(info.out());
  EXPECT_EQ(bi["complete"], true);
  bool found = false;
  for (const auto& t : bi["topics"]) {
    if (t["topic"] != topic) continue;
    found = true;
    EXPECT_EQ(t["messages"], kFrames);
    EXPECT_EQ(t["lost"], 0);
    EXPECT_EQ(t["type"], "argus::msg::Image");
    EXPECT_NEAR(t["rate_hz"].get<double>(), 30.0, 4.0);
  }
  EXPECT_TRUE(found) << info.out();
  Process same(binary_path("argus"), {"bag", "diff", file, file, "--topics", topic});
  EXPECT_EQ(same.wait(30s), 0) << same.out();
  EXPECT_NE(same.out().find("identical: 1 of 1 topics the same"), std::string::npos) << same.out();
}

TEST(Record, KillNineThenRecoverKeepsEverythingButTheLastHalfSecond) {
  DomainLease domain;
  const std::string topic = unique_name("rec") + "/image";
  const fs::path dir = fs::path(write_temp_file("placeholder", "")).parent_path();
  // The camera talks UDP only: a recorder killed inside one of Fast DDS' shared-memory locks
  // could otherwise stall or abort it ("Interprocess mutex timeout"). Should it die anyway,
  // the test starts a new one and says so.
  std::unique_ptr<Process> camera;
  auto ensure_camera = [&] {
    if (camera && camera->running()) return false;
    camera = std::make_unique<Process>(
        binary_path("argus-camera"),
        std::vector<std::string>{"--domain", domain.str(), "--topic", topic, "--rate", "30", "--set",
                                 "moving_texture.width_px=320", "--set", "moving_texture.height_px=240",
                                 "--set", "dds.participant_profile=argus_participant_udp"});
    return true;
  };
  (void)ensure_camera();
  std::set<std::string> killed_shm;  // what the killed recorders leave; cleaned at the end
  for (int run = 0; run < 3; ++run) {
    if (ensure_camera()) std::cerr << "run " << run << ": the camera had died, started a new one\n";
    const auto camera_pid = camera->pid();
    const std::string file = (dir / ("killed" + std::to_string(run) + ".mcap")).string();
    Process rec(binary_path("argus-record"), {"--domain", domain.str(), "-o", file, "--topics", topic});
    ASSERT_TRUE(eventually([&] { return rec.err().find("recording '" + topic) != std::string::npos; }, 20s))
        << rec.err();
    std::this_thread::sleep_for(std::chrono::milliseconds(1500 + 370 * run));  // a different moment each run
    for (const pid_t pid : {rec.pid(), camera->pid()}) {
      const auto shm = launch::mapped_shm_files(pid);
      killed_shm.insert(shm.begin(), shm.end());
    }
    const int64_t killed_at = time::wall_clock_ns();
    rec.signal(SIGKILL);
    ASSERT_EQ(rec.wait(10s), 128 + SIGKILL);

    const std::string fixed = (dir / ("fixed" + std::to_string(run) + ".mcap")).string();
    Process recover(binary_path("argus"), {"bag", "recover", file, "-o", fixed});
    ASSERT_EQ(recover.wait(60s), 0) << recover.err();
    std::string check;
    ASSERT_EQ(official_reader(fixed, &check), 0) << check;

    record::ScanReport report, torn;
    const auto images = recorded_images(fixed, topic, &report);
    const auto in_torn_file = recorded_images(file, topic, &torn);
    ASSERT_TRUE(report.complete);
    EXPECT_FALSE(torn.complete);
    ASSERT_GT(images.size(), 20u) << "run " << run;
    // Recovery keeps every message of every complete chunk, in order.
    ASSERT_EQ(images.size(), in_torn_file.size()) << "run " << run;
    for (size_t i = 0; i < images.size(); ++i) {
      ASSERT_EQ(images[i].seq, in_torn_file[i].seq) << "run " << run;
      ASSERT_EQ(images[i].fnv, in_torn_file[i].fnv) << "run " << run;
      if (i > 0) {
        ASSERT_GT(images[i].seq, images[i - 1].seq) << "run " << run;
      }
    }
    // (Gaps between frames are the live stream's business: a keep-last camera writer may
    // overwrite a frame a starved recorder did not fetch in time; the recorder counts those
    // as lost when it ends normally. The launch --record test asserts zero loss.)
    // Chunks reach the disk at least every 0.5 s: what was received before then is kept
    // (0.25 s of slack for this busy 2-core machine).
    const double lag_s = time::ns_to_s(killed_at - static_cast<int64_t>(images.back().log_ns));
    if (camera->running() && camera->pid() == camera_pid) {
      EXPECT_LT(lag_s, 0.75) << "run " << run << ": the last recovered frame is " << lag_s << " s old";
    }
  }
  camera->signal(SIGTERM);
  EXPECT_TRUE(camera->wait(10s).has_value());
  // No launcher ran here: the test removes what the killed recorders left, and checks it could.
  (void)launch::remove_unused_shm_files(killed_shm);
  for (const auto& f : killed_shm) EXPECT_FALSE(fs::exists(f)) << f;
}

// A small tmpfs of its own, unmounted when the test ends (however it ends).
class SmallTmpfs {
 public:
  SmallTmpfs(const std::string& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir_);
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, ("size=" + size).c_str()) != 0)
      throw std::runtime_error("mount tmpfs on " + dir_ + ": " + std::strerror(errno));
  }
  ~SmallTmpfs() { ::umount2(dir_.c_str(), MNT_DETACH); }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;

 private:
  std::string dir_;
};

TEST(Record, FileSystemFullGivesAClearErrorARecoverableFileAndExitOne) {
  // A real full disk: the recording goes to a 3 MB tmpfs. (A file-size limit, RLIMIT_FSIZE, fails
  // the writes the same way but also applies to Fast DDS' shared-memory segments in /dev/shm: the
  // recorder then failed to size them and left their empty files behind.)
  if (::geteuid() != 0) GTEST_SKIP() << "mounting the small tmpfs needs root (CI runs as root)";
  DomainLease domain;
  const std::string topic = unique_name("full") + "/image";
  const std::string dir = temp_dir();
  const SmallTmpfs disk(dir + "/disk", "3m");
  const std::string file = dir + "/disk/full.mcap";
  Process rec(binary_path("argus-record"), {"--domain", domain.str(), "-o", file, "--topics", topic});
  ASSERT_TRUE(eventually([&] { return rec.err().find("recording to") != std::string::npos; }, 20s)) << rec.err();
  Process camera(binary_path("argus-camera"),
                 {"--domain", domain.str(), "--topic", topic, "--rate", "30", "--frames", "150", "--set",
                  "moving_texture.width_px=320", "--set", "moving_texture.height_px=240"});
  // 230 KB a frame before compression: the limit is reached within a few seconds.
  const auto code = rec.wait(60s);
  ASSERT_TRUE(code.has_value()) << "the recorder did not stop at the write error\n" << rec.err();
  EXPECT_EQ(*code, 1) << rec.err();
  EXPECT_NE(rec.err().find("no space for the file; `argus bag recover` restores what was written"),
            std::string::npos)
      << rec.err();
  EXPECT_NE(rec.out().find("stored"), std::string::npos) << "the summary is printed anyway\n" << rec.out();
  camera.signal(SIGTERM);
  EXPECT_TRUE(camera.wait(20s).has_value());

  const std::string fixed = dir + "/fixed.mcap";
  Process recover(binary_path("argus"), {"bag", "recover", file, "-o", fixed});
  ASSERT_EQ(recover.wait(60s), 0) << recover.err();
  std::string check;
  ASSERT_EQ(official_reader(fixed, &check), 0) << check;
  record::ScanReport report;
  const auto images = recorded_images(fixed, topic, &report);
  EXPECT_TRUE(report.complete);
  EXPECT_GE(images.size(), 5u) << "complete chunks before the limit are kept";
  EXPECT_LE(fs::file_size(file), 3u << 20);
  for (size_t i = 1; i < images.size(); ++i) EXPECT_GT(images[i].seq, images[i - 1].seq);
}

TEST(Record, SnapshotModeWritesTheLastSecondsWhenAskedByTopicOrSignal) {
  const std::string topic = unique_name("snap") + "/image";
  const std::string dir = temp_dir("argus_snapshot");
  const std::string manifest =
      "process {\n"
      "  name: \"camera\"\n"
      "  binary: \"argus-camera\"\n"
      "  args: [\"--topic\", \"" + topic + "\", \"--rate\", \"25\"]\n"
      "}\n"
      "process {\n"
      "  name: \"recorder\"\n"
      "  binary: \"argus-record\"\n"
      "  args: [\"-o\", \"" + dir + "/run.mcap\", \"--topics\", \"" + topic + "\", \"--snapshot-seconds\", \"1.5\"]\n"
      "  ready { status: true timeout_s: 20 }\n"
      "}\n";
  Scenario s(write_temp_file("launch.pbtxt", manifest));
  ASSERT_TRUE(s.wait_ready(30s)) << s.output();
  ASSERT_TRUE(s.wait_for_output("recording '" + topic + "'", 20s)) << s.output();
  std::this_thread::sleep_for(2500ms);  // more than the window has gone by
  Process ask(binary_path("argus"), {"bag", "snapshot", "--domain", std::to_string(s.domain()), "--reason", "lost it"});
  ASSERT_EQ(ask.wait(30s), 0) << ask.err();
  ASSERT_TRUE(s.wait_for_output("snapshot " + dir + "/run_snapshot_000.mcap", 20s)) << s.output();
  const auto pid = s.pid_of("recorder");
  ASSERT_TRUE(pid);
  ASSERT_EQ(::kill(*pid, SIGUSR1), 0);
  ASSERT_TRUE(s.wait_for_output("snapshot " + dir + "/run_snapshot_001.mcap", 20s)) << s.output();
  EXPECT_EQ(s.stop(), 0) << s.output();
  s.expect_clean();
  EXPECT_FALSE(fs::exists(dir + "/run.mcap"));  // nothing is written continuously
  for (const auto& [file, reason] : {std::pair{"run_snapshot_000.mcap", "lost it"}, std::pair{"run_snapshot_001.mcap", "signal"}}) {
    const record::BagInfo info = record::bag_info(dir + "/" + file);
    EXPECT_TRUE(info.scan.complete) << file;
    ASSERT_EQ(info.topics.size(), 1u) << file;
    // The last 1.5 s of a 25 Hz camera: 37-38 frames; a loaded machine delivers some late or
    // in bursts, so the bounds are loose, but a snapshot of the window and no more.
    EXPECT_GE(info.topics[0].messages, 15u) << file;
    EXPECT_LE(info.topics[0].messages, 40u) << file;
    EXPECT_LE(info.duration_s(), 1.5) << file;
    EXPECT_GE(info.duration_s(), 0.8) << file;
    EXPECT_EQ(info.scan.metadata.at("argus.snapshot").at("reason"), reason) << file;
    EXPECT_EQ(info.scan.metadata.at("argus.recorder").at("stored." + topic), std::to_string(info.topics[0].messages));
    std::string check;
    EXPECT_EQ(official_reader(dir + "/" + file, &check), 0) << check;
  }
}

TEST(Record, SnapshotWithoutARecorderSaysHowToStartOne) {
  DomainLease d;
  Process ask(binary_path("argus"), {"bag", "snapshot", "--domain", std::to_string(d.id()), "--wait", "1"});
  EXPECT_EQ(ask.wait(30s), 1);
  EXPECT_NE(ask.err().find("argus-record --snapshot-seconds"), std::string::npos) << ask.err();
}

}  // namespace
}  // namespace argus::test
