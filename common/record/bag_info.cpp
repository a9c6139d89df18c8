#include "common/record/bag_info.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/core/utf8.hpp"

namespace argus::record {

double TopicInfo::rate_hz() const {
  if (messages < 2 || last_log_ns <= first_log_ns) return 0.0;
  return static_cast<double>(messages - 1) / (static_cast<double>(last_log_ns - first_log_ns) * 1e-9);
}

double BagInfo::duration_s() const {
  return last_log_ns > first_log_ns ? static_cast<double>(last_log_ns - first_log_ns) * 1e-9 : 0.0;
}

BagInfo bag_info(const std::string& path) {
  BagInfo info;
  info.path = path;
  std::map<uint16_t, SchemaRecord> schemas;
  std::map<uint16_t, TopicInfo> by_channel;
  ScanVisitor v;
  v.on_schema = [&](const SchemaRecord& s) { schemas[s.id] = s; };
  v.on_channel = [&](const ChannelRecord& c) {
    TopicInfo& t = by_channel[c.id];
    t.topic = c.topic;
    t.message_encoding = c.message_encoding;
    if (auto it = schemas.find(c.schema_id); it != schemas.end()) {
      t.type = it->second.name;
      t.schema_encoding = it->second.encoding;
    } else if (auto m = c.metadata.find("dds_type"); m != c.metadata.end()) {
      t.type = m->second;
    }
  };
  v.on_message = [&](const MessageView& m) {
    TopicInfo& t = by_channel[m.channel_id];
    if (t.messages == 0 || m.log_time_ns < t.first_log_ns) t.first_log_ns = m.log_time_ns;
    t.last_log_ns = std::max(t.last_log_ns, m.log_time_ns);
    ++t.messages;
    t.bytes += m.data.size();
  };
  info.scan = scan_mcap(path, v);
  const auto meta = info.scan.metadata.find("argus.recorder");
  for (auto& [id, t] : by_channel) {
    if (meta != info.scan.metadata.end()) {
      // Damaged or foreign metadata is not a number: then the count stays unknown (-1).
      const auto count = [&](const std::string& key) -> int64_t {
        const auto l = meta->second.find(key + t.topic);
        if (l == meta->second.end()) return -1;
        int64_t n = -1;
        const char* end = l->second.data() + l->second.size();
        const auto [p, ec] = std::from_chars(l->second.data(), end, n);
        return ec == std::errc() && p == end && n >= 0 ? n : -1;
      };
      t.lost = count("lost.");
      t.stored = count("stored.");
    }
    if (t.messages > 0) {
      if (info.first_log_ns == 0 || t.first_log_ns < info.first_log_ns) info.first_log_ns = t.first_log_ns;
      info.last_log_ns = std::max(info.last_log_ns, t.last_log_ns);
    }
    info.topics.push_back(t);
  }
  std::sort(info.topics.begin(), info.topics.end(),
            [](const TopicInfo& a, const TopicInfo& b) { return a.topic < b.topic; });
  if (meta != info.scan.metadata.end()) {
    for (const auto& [key, value] : meta->second) {
      if (key.rfind("clock_step.", 0) != 0) continue;
      // "<log_ns> <step_ns>"; damaged or foreign values are left out.
      RecordedClockStep c;
      const char* end = value.data() + value.size();
      const auto a = std::from_chars(value.data(), end, c.log_ns);
      if (a.ec != std::errc() || a.ptr == end || *a.ptr != ' ') continue;
      const auto b = std::from_chars(a.ptr + 1, end, c.step_ns);
      if (b.ec != std::errc() || b.ptr != end) continue;
      info.clock_steps.push_back(c);
    }
    std::sort(info.clock_steps.begin(), info.clock_steps.end(),
              [](const RecordedClockStep& a, const RecordedClockStep& b) { return a.log_ns < b.log_ns; });
  }
  return info;
}

std::string format_bag_info(const BagInfo& info) {
  const ScanReport& s = info.scan;
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  uint64_t compressed = 0, uncompressed = 0;
  std::map<std::string, int> compressions;
  for (const auto& c : s.chunks) {
    compressed += c.compressed_size;
    uncompressed += c.uncompressed_size;
    ++compressions[c.compression.empty() ? "none" : c.compression];
  }
  out << "file:        " << info.path << "\n";
  out << "size:        " << static_cast<double>(s.file_size) / 1e6 << " MB";
  if (uncompressed > 0) out << " (chunks " << static_cast<double>(compressed) / static_cast<double>(uncompressed) * 100.0 << "% of raw)";
  out << "\n";
  out << "library:     " << s.library << "\n";
  out << "state:       " << (s.complete ? (s.summary_crc_ok ? "complete, summary CRC ok" : "complete, SUMMARY CRC MISMATCH")
                                        : "INCOMPLETE (run `argus bag recover`)") << "\n";
  out << "duration:    " << info.duration_s() << " s\n";
  if (!info.clock_steps.empty()) {
    out << "clock:       the wall clock stepped";
    const char* sep = " ";
    for (const auto& c : info.clock_steps) {
      const double at_s = c.log_ns >= static_cast<int64_t>(info.first_log_ns)
                              ? static_cast<double>(c.log_ns - static_cast<int64_t>(info.first_log_ns)) * 1e-9
                              : 0.0;
      out << sep << (c.step_ns > 0 ? "ahead " : "back ") << std::setprecision(3)
          << std::abs(static_cast<double>(c.step_ns) * 1e-9) << std::setprecision(2) << " s at " << at_s << " s";
      sep = ", ";
    }
    out << " (log times do not step; REALTIME stamps jump with it)\n";
  }
  out << "messages:    " << s.messages << " in " << s.chunks.size() << " chunks";
  for (const auto& [c, n] : compressions) out << " (" << n << " " << c << ")";
  if (s.bad_chunks > 0) out << ", " << s.bad_chunks << " DAMAGED chunks skipped";
  out << "\n";
  size_t w = 5, wt = 4;
  for (const auto& t : info.topics) {
    w = std::max(w, t.topic.size());
    wt = std::max(wt, t.type.size());
  }
  out << "topics:\n  " << std::left << std::setw(static_cast<int>(w + 2)) << "topic" << std::setw(static_cast<int>(wt + 2))
      << "type" << std::right << std::setw(10) << "messages" << std::setw(10) << "rate Hz" << std::setw(12) << "MB"
      << std::setw(8) << "lost" << "\n";
  for (const auto& t : info.topics) {
    out << "  " << std::left << std::setw(static_cast<int>(w + 2)) << t.topic << std::setw(static_cast<int>(wt + 2)) << t.type
        << std::right << std::setw(10) << t.messages << std::setw(10) << t.rate_hz() << std::setw(12)
        << static_cast<double>(t.bytes) / 1e6 << std::setw(8) << (t.lost < 0 ? std::string("-") : std::to_string(t.lost))
        << "\n";
  }
  for (const auto& p : s.problems) out << "problem:     " << p << "\n";
  return out.str();
}

nlohmann::ordered_json bag_info_json(const BagInfo& info) {
  nlohmann::ordered_json j;
  // Names and problems come from the file's bytes: JSON needs them as valid UTF-8.
  j["file"] = valid_utf8(info.path);
  j["size_bytes"] = info.scan.file_size;
  j["complete"] = info.scan.complete;
  j["summary_crc_ok"] = info.scan.summary_crc_ok;
  j["library"] = valid_utf8(info.scan.library);
  j["duration_s"] = info.duration_s();
  j["start_log_ns"] = info.first_log_ns;
  j["end_log_ns"] = info.last_log_ns;
  j["messages"] = info.scan.messages;
  j["chunks"] = info.scan.chunks.size();
  j["damaged_chunks"] = info.scan.bad_chunks;
  j["topics"] = nlohmann::ordered_json::array();
  for (const auto& t : info.topics) {
    j["topics"].push_back({{"topic", valid_utf8(t.topic)}, {"type", valid_utf8(t.type)}, {"messages", t.messages},
                           {"bytes", t.bytes}, {"rate_hz", t.rate_hz()}, {"lost", t.lost}});
  }
  j["clock_steps"] = nlohmann::ordered_json::array();
  for (const auto& c : info.clock_steps) j["clock_steps"].push_back({{"log_ns", c.log_ns}, {"step_ns", c.step_ns}});
  j["problems"] = nlohmann::ordered_json::array();
  for (const auto& p : info.scan.problems) j["problems"].push_back(valid_utf8(p));
  return j;
}

}  // namespace argus::record
