#include "common/record/bag_edit.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "common/core/error.hpp"
#include "common/core/format.hpp"
#include "common/record/mcap_reader.hpp"
#include "common/record/recording_reader.hpp"

namespace argus::record {
namespace fs = std::filesystem;

uint64_t EditReport::total() const {
  uint64_t n = 0;
  for (const auto& [topic, count] : messages) n += count;
  return n;
}

namespace {

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

// Channels and schemas of the output, made on first use from the inputs' records.
class ChannelCopier {
 public:
  explicit ChannelCopier(McapWriter& w) : w_(w) {}
  uint16_t channel(const RecordedTopic& t, const std::string& file) {
    const std::string schema_bytes = t.schema ? std::string(t.schema->data.begin(), t.schema->data.end()) : "";
    if (auto it = channels_.find(t.topic); it != channels_.end()) {
      if (it->second.type != t.type) {
        throw usage_error("'" + t.topic + "' is " + it->second.type + " in " + it->second.file + " but " + t.type +
                          " in " + file + ": one topic cannot have two types (leave one out with --exclude)");
      }
      if (it->second.schema != schema_bytes) {
        throw usage_error("'" + t.topic + "' (" + t.type + ") has another IDL in " + file + " than in " +
                          it->second.file + ": its messages would decode wrongly under one schema "
                          "(leave the topic out with --exclude)");
      }
      return it->second.id;
    }
    uint16_t schema = 0;
    if (t.schema) {
      const auto key = t.schema->name + '\0' + t.schema->encoding + '\0' +
                       std::string(t.schema->data.begin(), t.schema->data.end());
      auto s = schemas_.find(key);
      if (s == schemas_.end()) {
        s = schemas_.emplace(key, w_.add_schema(t.schema->name, t.schema->encoding, t.schema->data)).first;
      }
      schema = s->second;
    }
    const uint16_t id = w_.add_channel(schema, t.topic, t.message_encoding, t.channel_metadata);
    channels_[t.topic] = Channel{id, t.type, file, schema_bytes};
    return id;
  }

 private:
  struct Channel {
    uint16_t id;
    std::string type, file, schema;
  };
  McapWriter& w_;
  std::map<std::string, Channel> channels_;
  std::map<std::string, uint16_t> schemas_;
};

WriterOptions writer_options(Compression c) {
  WriterOptions o;
  o.compression = c;
  o.library = "argus bag";
  return o;
}

void add_problems(EditReport& r, const std::string& file, const ScanReport& scan) {
  for (const auto& p : scan.problems) r.problems.push_back(file + ": " + p);
}

// The recorder's counts of the new file: stored.<topic> is what it holds; lost.<topic> what
// the recordings it came from lost (summed), for the topics it holds. The rest of that record
// (clock steps ...) is the first input's.
std::map<std::string, std::string> recorder_counts(const EditReport& r,
                                                   const std::vector<const std::map<std::string, std::string>*>& inputs) {
  std::map<std::string, std::string> out;
  if (!inputs.empty() && inputs.front() != nullptr) {
    for (const auto& [k, v] : *inputs.front()) {
      if (k.rfind("stored.", 0) != 0 && k.rfind("lost.", 0) != 0) out[k] = v;
    }
  }
  for (const auto& [topic, n] : r.messages) {
    out["stored." + topic] = std::to_string(n);
    uint64_t lost = 0;
    bool known = false;
    for (const auto* m : inputs) {
      if (m == nullptr) continue;
      const auto it = m->find("lost." + topic);
      if (it == m->end()) continue;
      uint64_t v = 0;
      const char* end = it->second.data() + it->second.size();
      const auto [p, ec] = std::from_chars(it->second.data(), end, v);
      if (ec == std::errc() && p == end) {
        lost += v;
        known = true;
      }
    }
    if (known) out["lost." + topic] = std::to_string(lost);
  }
  return out;
}

const std::map<std::string, std::string>* recorder_record(const ScanReport& scan) {
  const auto it = scan.metadata.find("argus.recorder");
  return it == scan.metadata.end() ? nullptr : &it->second;
}

std::string topics_of(const std::string& file) {
  std::string names;
  ScanVisitor v;
  v.skip_chunks = true;
  std::map<std::string, bool> seen;
  v.on_channel = [&](const ChannelRecord& c) { seen[c.topic] = true; };
  (void)scan_mcap(file, v);
  for (const auto& [t, yes] : seen) names += (names.empty() ? "" : ", ") + t;
  return names.empty() ? "none" : names;
}

}  // namespace

EditReport filter_recording(const std::string& in, const std::string& out, const FilterOptions& o) {
  if (same_file(in, out)) throw usage_error("the output must be another file than the input '" + in + "'");
  EditReport r;
  // The recording's span first (its first and last log times), for the relative range.
  {
    RecordingReader all(in);
    RecordedMessage m;
    bool first = true;
    while (all.next(m)) {
      if (first) r.input_first_log_ns = m.log_time_ns;
      first = false;
      r.input_last_log_ns = m.log_time_ns;
    }
    if (first) throw usage_error("'" + in + "' holds no readable message");
  }
  const double length_s = static_cast<double>(r.input_last_log_ns - r.input_first_log_ns) * 1e-9;
  const auto at = [&](double s) { return r.input_first_log_ns + static_cast<uint64_t>(std::llround(s * 1e9)); };
  ReadOptions ro;
  ro.topics = o.topics;
  if (o.start_s) {
    if (*o.start_s < 0 || *o.start_s > length_s) {
      throw usage_error("--start " + format::fixed(*o.start_s, 3) + " s is outside the recording (" +
                        format::fixed(length_s, 3) + " s long)");
    }
    ro.start_ns = at(*o.start_s);
  }
  if (o.end_s) {
    if (*o.end_s <= (o.start_s ? *o.start_s : 0.0)) {
      throw usage_error("--end " + format::fixed(*o.end_s, 3) + " s is not after the start");
    }
    ro.end_ns = at(*o.end_s);
  }
  RecordingReader reader(in, ro);
  McapWriter w(out, writer_options(o.compression));
  ChannelCopier channels(w);
  RecordedMessage m;
  while (reader.next(m)) {
    if (r.total() == 0) r.first_log_ns = m.log_time_ns;
    r.last_log_ns = m.log_time_ns;
    w.write(channels.channel(*m.topic, in), m.sequence, m.log_time_ns, m.publish_time_ns, m.data);
    ++r.messages[m.topic->topic];
  }
  for (const auto& [name, values] : reader.report().metadata) {
    if (name != "argus.recorder") w.add_metadata(name, values);
  }
  if (const auto* rec = recorder_record(reader.report())) w.add_metadata("argus.recorder", recorder_counts(r, {rec}));
  w.close();
  add_problems(r, in, reader.report());
  if (r.total() == 0) {
    std::error_code ec;
    fs::remove(out, ec);
    bool any_topic = false;
    for (const auto& [id, t] : reader.topics()) any_topic = any_topic || o.topics.selected(t->topic);
    if (!any_topic) throw usage_error("no topic of '" + in + "' is selected; it has: " + topics_of(in));
    throw usage_error("no message of the selected topics lies in the range");
  }
  return r;
}

EditReport merge_recordings(const std::vector<std::string>& inputs, const std::string& out, Compression c) {
  if (inputs.size() < 2) throw usage_error("merge needs at least two recordings");
  for (const auto& in : inputs) {
    if (same_file(in, out)) throw usage_error("the output must be another file than the input '" + in + "'");
  }
  MergedReader merged(inputs);
  McapWriter w(out, writer_options(c));
  ChannelCopier channels(w);
  EditReport r;
  RecordedMessage m;
  size_t from = 0;
  while (merged.next(m, &from)) {
    if (r.total() == 0) r.first_log_ns = m.log_time_ns;
    r.last_log_ns = m.log_time_ns;
    w.write(channels.channel(*m.topic, inputs[from]), m.sequence, m.log_time_ns, m.publish_time_ns, m.data);
    ++r.messages[m.topic->topic];
  }
  std::map<std::string, std::map<std::string, std::string>> written;
  std::vector<const std::map<std::string, std::string>*> recorders;
  for (size_t i = 0; i < merged.size(); ++i) recorders.push_back(recorder_record(merged.reader(i).report()));
  if (std::any_of(recorders.begin(), recorders.end(), [](const auto* p) { return p != nullptr; })) {
    written["argus.recorder"] = recorder_counts(r, recorders);
    w.add_metadata("argus.recorder", written["argus.recorder"]);
  }
  for (size_t i = 0; i < merged.size(); ++i) {
    add_problems(r, inputs[i], merged.reader(i).report());
    for (const auto& [name, values] : merged.reader(i).report().metadata) {
      if (name == "argus.recorder") continue;  // written above, for the merged file
      auto it = written.find(name);
      if (it != written.end() && it->second == values) continue;
      const std::string key = it == written.end() ? name : name + "@" + fs::path(inputs[i]).filename().string();
      written[key] = values;
      w.add_metadata(key, values);
    }
  }
  w.close();
  return r;
}

std::string format_edit(const EditReport& r, const std::string& out) {
  std::ostringstream s;
  s << "wrote " << out << ": " << r.total() << " messages of " << r.messages.size() << " topics, "
    << format::fixed(static_cast<double>(r.last_log_ns - r.first_log_ns) * 1e-9, 3) << " s";
  if (r.input_first_log_ns != 0 && r.first_log_ns >= r.input_first_log_ns) {
    s << " (from " << format::fixed(static_cast<double>(r.first_log_ns - r.input_first_log_ns) * 1e-9, 3)
      << " to " << format::fixed(static_cast<double>(r.last_log_ns - r.input_first_log_ns) * 1e-9, 3)
      << " s of the input)";
  }
  s << "\n";
  for (const auto& [topic, n] : r.messages) s << "  " << topic << ": " << n << "\n";
  for (const auto& p : r.problems) s << "  input problem (skipped): " << p << "\n";
  return s.str();
}

}  // namespace argus::record
