// argus monitor against a running camera: in a terminal (tmux: the screen as a person sees it,
// 'q' quits) and once as JSON for scripts.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <thread>

#include "tests/support/scenario.hpp"

namespace argus::test {
namespace {

using namespace std::chrono_literals;

std::string manifest(const std::string& topic) {
  return "process {\n"
         "  name: \"camera\"\n"
         "  binary: \"argus-camera\"\n"
         "  args: [\"--topic\", \"" + topic + "\", \"--rate\", \"25\"]\n"
         "  ready { status: true timeout_s: 20 }\n"
         "}\n";
}

// tmux on a server (socket) of the test's own, so that nothing is shared with other tests.
struct Tmux {
  std::string socket = unique_name("argus_monitor");
  std::optional<int> run(const std::vector<std::string>& args, std::string* out = nullptr) const {
    std::vector<std::string> a = {"-L", socket};
    a.insert(a.end(), args.begin(), args.end());
    Process p("/usr/bin/tmux", a);
    const auto code = p.wait(10s);
    if (out != nullptr) *out = p.out();
    return code;
  }
  ~Tmux() { (void)run({"kill-server"}); }
};

TEST(Monitor, ShowsTheCamerasTopicAndStatusInATerminalAndQuitsOnQ) {
  const std::string topic = unique_name("mon") + "/image";
  Scenario s(write_temp_file("launch.pbtxt", manifest(topic)));
  ASSERT_TRUE(s.wait_ready(30s)) << s.output();
  Tmux tmux;
  const std::string command = binary_path("argus") + " monitor --domain " + std::to_string(s.domain());
  ASSERT_EQ(tmux.run({"new-session", "-d", "-s", "mon", "-x", "200", "-y", "40", command}), 0);
  std::string screen;
  bool seen = false;
  for (int i = 0; i < 100 && !seen; ++i) {
    std::this_thread::sleep_for(200ms);
    (void)tmux.run({"capture-pane", "-p", "-t", "mon"}, &screen);
    // A refreshed screen with the camera's topic at a rate above 0 and its RUNNING status.
    const auto row = screen.find(topic);
    if (row == std::string::npos || screen.find("camera") == std::string::npos) continue;
    const std::string line = screen.substr(row, screen.find('\n', row) - row);
    seen = line.find("argus::msg::Image") != std::string::npos && line.find(" 0.0 ") == std::string::npos &&
           screen.find("RUNNING") != std::string::npos;
  }
  EXPECT_TRUE(seen) << screen;
  EXPECT_NE(screen.find("argus monitor  domain " + std::to_string(s.domain())), std::string::npos) << screen;
  ASSERT_EQ(tmux.run({"send-keys", "-t", "mon", "q"}), 0);
  bool gone = false;
  for (int i = 0; i < 50 && !gone; ++i) {
    std::this_thread::sleep_for(100ms);
    gone = tmux.run({"has-session", "-t", "mon"}) != 0;  // the monitor quit, its window closed
  }
  EXPECT_TRUE(gone) << "the monitor did not quit on 'q'";
  EXPECT_EQ(s.stop(), 0);
  s.expect_clean();
}

TEST(Monitor, OnceAsJsonForScripts) {
  const std::string topic = unique_name("mon") + "/image";
  Scenario s(write_temp_file("launch.pbtxt", manifest(topic)));
  ASSERT_TRUE(s.wait_ready(30s)) << s.output();
  Process p(binary_path("argus"), {"monitor", "--once", "--json", "--settle", "3", "--domain", std::to_string(s.domain())});
  ASSERT_EQ(p.wait(30s), 0) << p.err();
  const auto j = nlohmann::json::parse(p.out());
  bool image = false;
  for (const auto& t : j["topics"]) {
    if (t["topic"] != topic) continue;
    image = true;
    // The camera's 25 Hz (a best-effort look may miss frames on a busy machine: not fewer than
    // half), each sample a 640x480 bgr8 frame and its header.
    const double hz = t["rate_hz"].get<double>();
    EXPECT_GT(hz, 12.0) << t;
    EXPECT_LT(hz, 28.0) << t;
    EXPECT_NEAR(t["mb_per_s"].get<double>() * 1e6 / hz, 640.0 * 480 * 3, 200.0) << t;
    EXPECT_GE(t["messages"].get<uint64_t>(), 30u) << t;
  }
  EXPECT_TRUE(image) << p.out();
  ASSERT_FALSE(j["services"].empty()) << p.out();
  EXPECT_EQ(j["services"][0]["service"], "camera");
  EXPECT_EQ(j["services"][0]["state"], "RUNNING");
  EXPECT_EQ(s.stop(), 0);
  s.expect_clean();
}

}  // namespace
}  // namespace argus::test
