#include "common/introspect/monitor.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <memory>
#include <sstream>

#include "argus/msg/systemPubSubTypes.h"
#include "common/core/format.hpp"
#include "common/dds/cdr_decode.hpp"
#include "common/dds/raw_type.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/topics.hpp"
#include "common/introspect/observer.hpp"

namespace argus::introspect {
using namespace std::chrono_literals;

namespace {

std::string cell(const std::string& s, size_t w) {
  std::string c = s.size() > w ? s.substr(0, w - 1) + "~" : s;
  return c + std::string(w + 2 - c.size(), ' ');
}
std::string num(double v, int digits) { return format::fixed(v, digits); }

// stdin in non-canonical mode while the monitor runs on a terminal (for 'q'); restored after.
class KeyReader {
 public:
  KeyReader() {
    if (::isatty(STDIN_FILENO) == 0 || ::tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    active_ = ::tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~KeyReader() {
    if (active_) ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  KeyReader(const KeyReader&) = delete;
  KeyReader& operator=(const KeyReader&) = delete;
  /// True when 'q' was typed.
  bool quit() {
    if (!active_) return false;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    while (::poll(&p, 1, 0) > 0) {
      char c = 0;
      if (::read(STDIN_FILENO, &c, 1) != 1) return false;
      if (c == 'q' || c == 'Q') return true;
    }
    return false;
  }

 private:
  termios saved_{};
  bool active_ = false;
};

struct TopicState {
  std::unique_ptr<dds::RawReader> reader;
  std::string type;
  uint64_t messages = 0, interval_messages = 0, interval_bytes = 0, missed = 0;
  double interval_latency_s = 0;
  uint64_t interval_latency_n = 0;
  std::map<std::array<uint8_t, 16>, uint64_t> last_sequence;  // per writer
  std::chrono::steady_clock::time_point interval_start;         // since the reader exists at least
};

std::string clock_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char b[16];
  std::strftime(b, sizeof b, "%H:%M:%S", &tm);
  return b;
}

}  // namespace

std::string render_monitor(const MonitorSnapshot& s, size_t width) {
  std::ostringstream o;
  const auto line = [&](const std::string& l) { o << (l.size() > width ? l.substr(0, width) : l) << "\n"; };
  line("argus monitor  domain " + std::to_string(s.domain) + "  " + s.clock + "  " + std::to_string(s.topics.size()) +
       " topics, " + std::to_string(s.services.size()) + " services   (q quits)");
  line("");
  line(cell("TOPIC", 32) + cell("TYPE", 28) + cell("HZ", 8) + cell("MB/S", 8) + cell("LAT MS", 7) + cell("MISSED", 7) +
       cell("W/R", 5) + "TOTAL");
  for (const auto& t : s.topics) {
    line(cell(t.topic, 32) + cell(t.type, 28) + cell(num(t.rate_hz, 1), 8) + cell(num(t.mb_per_s, 2), 8) +
         cell(t.latency_ms < 0 ? "-" : num(t.latency_ms, 2), 7) + cell(std::to_string(t.missed), 7) +
         cell(std::to_string(t.writers) + "/" + std::to_string(t.readers), 5) + std::to_string(t.messages));
  }
  line("");
  line(cell("SERVICE", 20) + cell("STATE", 10) + cell("PID", 8) + cell("IN", 9) + cell("OUT", 9) + cell("ERRORS", 7) +
       cell("DROPPED", 8) + "STATUS");
  for (const auto& v : s.services) {
    const std::string state = v.age_s > 3.0 ? v.state + "?" : v.state;  // no heartbeat for 3 s
    line(cell(v.service, 20) + cell(state, 10) + cell(std::to_string(v.pid), 8) + cell(std::to_string(v.messages_in), 9) +
         cell(std::to_string(v.messages_out), 9) + cell(std::to_string(v.input_errors), 7) +
         cell(std::to_string(v.dropped), 8) + v.text);
  }
  if (s.services.empty()) line("(no service status on system/status yet)");
  return o.str();
}

int run_monitor(const MonitorOptions& o, app::ShutdownSignal& shutdown, std::ostream& out) {
  if (o.refresh_s <= 0) throw usage_error("--refresh must be > 0 s");
  Observer obs(o.domain, "argus-monitor");
  std::map<std::string, TopicState> topics;
  std::map<std::string, std::pair<msg::ServiceStatus, std::chrono::steady_clock::time_point>> services;
  KeyReader keys;
  dds::RawSample sample;
  dds::SampleMeta meta;
  msg::ServiceStatus st;
  const auto start = std::chrono::steady_clock::now();
  auto next_print = start + (o.once ? ms(o.settle_s) : ms(std::min(o.refresh_s, 0.5)));
  while (!shutdown.requested() && !keys.quit()) {
    // New topics get a best-effort reader of their own (never slowing a writer down).
    for (const auto& t : obs.monitor.topics()) {
      if (t.writers == 0 || topics.count(t.name) != 0) continue;
      TopicState& ts = topics[t.name];
      ts.type = t.type_name;
      ts.reader = std::make_unique<dds::RawReader>(obs.participant, t.name, t.type_name, qos::kMonitor,
                                                   dds::ReaderOptions{1024});
      ts.interval_start = std::chrono::steady_clock::now();
    }
    for (auto& [name, ts] : topics) {
      while (ts.reader->take(sample, &meta, 0ms)) {
        ++ts.messages;
        ++ts.interval_messages;
        ts.interval_bytes += sample.bytes.size();
        if (meta.source_timestamp_ns > 0) {
          ts.interval_latency_s += static_cast<double>(meta.reception_timestamp_ns - meta.source_timestamp_ns) * 1e-9;
          ++ts.interval_latency_n;
        }
        auto [it, first] = ts.last_sequence.try_emplace(meta.writer_guid, meta.writer_sequence);
        if (!first) {
          if (meta.writer_sequence > it->second + 1) ts.missed += meta.writer_sequence - it->second - 1;
          it->second = std::max(it->second, meta.writer_sequence);
        }
        // The services' heartbeats, decoded from the same raw samples (one participant cannot
        // hold a raw and a typed endpoint of one type).
        if (name == topics::kServiceStatus && dds::decode_cdr<msg::ServiceStatusPubSubType>(sample.bytes, st)) {
          services[st.service().to_string()] = {st, std::chrono::steady_clock::now()};
        }
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_print) {
      MonitorSnapshot snap;
      snap.domain = o.domain;
      snap.clock = clock_now();
      std::map<std::string, dds::TopicInfo> discovered;
      for (const auto& t : obs.monitor.topics()) discovered[t.name] = t;
      for (auto& [name, ts] : topics) {
        const double span = std::chrono::duration<double>(now - ts.interval_start).count();
        ts.interval_start = now;
        TopicRow r;
        r.topic = name;
        r.type = ts.type;
        r.writers = discovered[name].writers;
        r.readers = discovered[name].readers;
        r.rate_hz = span > 0 ? static_cast<double>(ts.interval_messages) / span : 0;
        r.mb_per_s = span > 0 ? static_cast<double>(ts.interval_bytes) / span / 1e6 : 0;
        r.latency_ms = ts.interval_latency_n > 0 ? ts.interval_latency_s / static_cast<double>(ts.interval_latency_n) * 1e3 : -1;
        r.messages = ts.messages;
        // Gaps in the writers' sequence numbers: what DDS lost and what the queue dropped alike.
        r.missed = ts.missed;
        snap.topics.push_back(r);
        ts.interval_messages = ts.interval_bytes = ts.interval_latency_n = 0;
        ts.interval_latency_s = 0;
      }
      for (const auto& [name, v] : services) {
        const auto& s = v.first;
        ServiceRow row;
        row.service = name;
        row.state = dds::state_name(s.state());
        row.text = s.text().to_string();
        row.pid = s.pid();
        row.messages_in = s.messages_in();
        row.messages_out = s.messages_out();
        row.input_errors = s.input_errors();
        row.dropped = s.dropped();
        row.age_s = std::chrono::duration<double>(now - v.second).count();
        snap.services.push_back(row);
      }
      next_print = now + ms(o.refresh_s);
      if (o.once && o.json) {
        nlohmann::ordered_json j{{"domain", o.domain}, {"topics", nlohmann::ordered_json::array()},
                                 {"services", nlohmann::ordered_json::array()}};
        for (const auto& t : snap.topics) {
          j["topics"].push_back({{"topic", t.topic}, {"type", t.type}, {"writers", t.writers}, {"readers", t.readers},
                                 {"rate_hz", t.rate_hz}, {"mb_per_s", t.mb_per_s}, {"latency_ms", t.latency_ms},
                                 {"messages", t.messages}, {"missed", t.missed}});
        }
        for (const auto& v : snap.services) {
          j["services"].push_back({{"service", v.service}, {"state", v.state}, {"pid", v.pid},
                                   {"messages_in", v.messages_in}, {"messages_out", v.messages_out},
                                   {"input_errors", v.input_errors}, {"dropped", v.dropped}, {"text", v.text}});
        }
        out << j.dump(2) << "\n";
        return 0;
      }
      // Clear and home (ANSI) before each screen; one screen and no escape codes with --once.
      if (!o.once) out << "\x1b[H\x1b[2J";
      out << render_monitor(snap) << std::flush;
      if (o.once) return 0;
    }
    if (shutdown.wait_for(20ms)) break;
  }
  return 0;
}

}  // namespace argus::introspect
