// argus-camera publishes vtest.avi; a separate argus-image-probe process receives it over DDS.
// Every frame arrives, in order, with the right size, increasing stamps, and the content the
// test decodes from the same file itself.

#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include <cinttypes>
#include <regex>
#include <sstream>

#include "common/core/checksum.hpp"
#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

const std::string kVtest = std::string(OPENCV_DATA_DIR) + "/vtest.avi";

struct ProbeLine {
  uint64_t seq;
  int64_t stamp_ns;
  int width, height;
  std::string encoding;
  size_t bytes;
  uint64_t fnv;
};

std::vector<ProbeLine> parse_probe(const std::string& out) {
  static const std::regex kLine(
      R"(image seq=(\d+) stamp_ns=(\d+) (\d+)x(\d+) (\w+) bytes=(\d+) fnv1a=([0-9a-f]{16}) latency_ms=)");
  std::vector<ProbeLine> lines;
  std::istringstream in(out);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_search(line, m, kLine)) continue;
    lines.push_back({std::stoull(m[1]), std::stoll(m[2]), std::stoi(m[3]), std::stoi(m[4]), m[5],
                     std::stoull(m[6]), std::stoull(m[7], nullptr, 16)});
  }
  return lines;
}

std::vector<uint64_t> decode_checksums(const std::string& path, int frames) {
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  std::vector<uint64_t> sums;
  cv::Mat f;
  while (static_cast<int>(sums.size()) < frames && cap.read(f)) {
    const cv::Mat c = f.isContinuous() ? f : f.clone();
    sums.push_back(fnv1a64({c.data, c.total() * c.elemSize()}));
  }
  return sums;
}

TEST(CameraToProbe, VtestFramesArriveIntactAndInOrder) {
  constexpr int kFrames = 120;
  // Under a sanitizer the probe (a checksum of every 1.3 MB frame) is slower than 60 Hz, and a
  // live image stream drops what a slow reader misses (keep-last 4): a slower camera there.
  constexpr int kRateHz = 60 / kSanitizerSlowdown;
  DomainLease domain;
  const std::string topic = unique_name("it_camera") + "/image";
  Process probe(binary_path("argus-image-probe"),
                {"--domain", domain.str(), "--topic", topic, "--count", std::to_string(kFrames),
                 "--timeout", "60"});
  Process camera(binary_path("argus-camera"),
                 {"--domain", domain.str(), "--source", "video:" + kVtest, "--topic", topic,
                  "--frames", std::to_string(kFrames), "--rate", std::to_string(kRateHz), "--wait-subscribers", "1"});

  const auto camera_code = camera.wait(60s);
  const auto probe_code = probe.wait(60s);
  ASSERT_EQ(camera_code, 0) << camera.err();
  ASSERT_EQ(probe_code, 0) << probe.out() << probe.err();

  EXPECT_NE(camera.out().find("published " + std::to_string(kFrames) +
                              " frames (768x576 bgr8)"),
            std::string::npos)
      << camera.out();
  EXPECT_NE(probe.out().find("received " + std::to_string(kFrames) +
                             " images on '" + topic + "'"),
            std::string::npos)
      << probe.out();
  EXPECT_NE(probe.out().find("0 dropped, 0 lost, 0 invalid"), std::string::npos) << probe.out();

  const auto lines = parse_probe(probe.out());
  const auto expected = decode_checksums(kVtest, kFrames);
  ASSERT_EQ(lines.size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(expected.size(), static_cast<size_t>(kFrames));
  for (size_t i = 0; i < lines.size(); ++i) {
    const ProbeLine& l = lines[i];
    EXPECT_EQ(l.seq, i);
    EXPECT_EQ(l.width, 768);
    EXPECT_EQ(l.height, 576);
    EXPECT_EQ(l.encoding, "bgr8");
    EXPECT_EQ(l.bytes, 768u * 576u * 3u);
    EXPECT_EQ(l.fnv, expected[i]) << "content of frame " << i;
    if (i > 0) {
      EXPECT_GT(l.stamp_ns, lines[i - 1].stamp_ns) << "frame " << i;
    }
  }
  // The stamps are one period apart on average (16.7 ms at 60 Hz).
  const double mean_ms = static_cast<double>(lines.back().stamp_ns - lines.front().stamp_ns) /
                         1e6 / (kFrames - 1);
  EXPECT_NEAR(mean_ms, 1000.0 / kRateHz, 3.0);
}

TEST(CameraToProbe, SyntheticSceneResizedToMono) {
  DomainLease domain;
  const std::string topic = unique_name("it_synth") + "/image";
  Process probe(binary_path("argus-image-probe"),
                {"--domain", domain.str(), "--topic", topic, "--count", "10", "--timeout", "30"});
  Process camera(binary_path("argus-camera"),
                 {"--domain", domain.str(), "--topic", topic, "--frames", "10", "--rate", "100",
                  "--wait-subscribers", "1", "--set", "output.width_px=320", "--set",
                  "output.height_px=240", "--set", "output.encoding=MONO8"});
  ASSERT_EQ(camera.wait(30s), 0) << camera.err();
  ASSERT_EQ(probe.wait(30s), 0) << probe.out() << probe.err();
  const auto lines = parse_probe(probe.out());
  ASSERT_EQ(lines.size(), 10u);
  for (const auto& l : lines) {
    EXPECT_EQ(l.width, 320);
    EXPECT_EQ(l.height, 240);
    EXPECT_EQ(l.encoding, "mono8");
    EXPECT_EQ(l.bytes, 320u * 240u);
  }
  // A moving scene: consecutive frames differ.
  EXPECT_NE(lines[0].fnv, lines[1].fnv);
}

}  // namespace
}  // namespace argus::test
