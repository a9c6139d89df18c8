#include "tests/support/recording.hpp"

#include <signal.h>

#include <map>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/record/mcap_reader.hpp"
#include "tests/support/domain.hpp"
#include "tests/support/process.hpp"

namespace argus::test {

using namespace std::chrono_literals;

void record_camera(const std::string& file, const std::string& topic, int frames, int width,
                   int height) {
  DomainLease d;
  Process rec(binary_path("argus-record"), {"--domain", d.str(), "-o", file, "--topics", topic});
  if (!eventually([&] { return rec.err().find("recording to") != std::string::npos; }, 20s)) {
    throw std::runtime_error("argus-record did not start: " + rec.err());
  }
  Process cam(binary_path("argus-camera"),
              {"--domain", d.str(), "--topic", topic, "--frames", std::to_string(frames), "--rate", "30",
               "--wait-subscribers", "1", "--set", "moving_texture.width_px=" + std::to_string(width),
               "--set", "moving_texture.height_px=" + std::to_string(height)});
  if (cam.wait(60s) != 0) throw std::runtime_error("argus-camera failed: " + cam.err());
  std::this_thread::sleep_for(300ms);
  rec.signal(SIGINT);
  if (rec.wait(30s) != 0) throw std::runtime_error("argus-record failed: " + rec.err() + rec.out());
}

std::vector<std::vector<uint8_t>> recorded_payloads(const std::string& file, const std::string& topic) {
  std::map<uint16_t, std::string> topics;
  std::vector<std::vector<uint8_t>> out;
  record::ScanVisitor v;
  v.on_channel = [&](const record::ChannelRecord& c) { topics[c.id] = c.topic; };
  v.on_message = [&](const record::MessageView& m) {
    if (topics[m.channel_id] == topic) out.emplace_back(m.data.begin(), m.data.end());
  };
  (void)record::scan_mcap(file, v);
  return out;
}

BagCounts bag_counts(const std::string& file) {
  Process info(binary_path("argus"), {"bag", "info", "--json", file});
  if (info.wait(30s) != 0) throw std::runtime_error("argus bag info failed: " + info.err());
  BagCounts c;
  c.json = info.out();
  const auto j = nlohmann::json::parse(c.json);
  c.complete = j["complete"].get<bool>();
  for (const auto& t : j["topics"]) {
    c.topics[t["topic"].get<std::string>()] = {t["messages"].get<int64_t>(), t["lost"].get<int64_t>()};
  }
  return c;
}

}  // namespace argus::test
