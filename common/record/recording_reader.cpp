#include "common/record/recording_reader.hpp"

#include "common/core/error.hpp"

namespace argus::record {

RecordingReader::RecordingReader(const std::string& path, ReadOptions options)
    : options_(std::move(options)),
      scanner_(path, ScannerOptions{false}) {}

void RecordingReader::add_channel(const ChannelRecord& c) {
  if (topics_.count(c.id) != 0) return;  // the summary repeats channels; the first one counts
  auto& slot = topics_[c.id];
  slot = std::make_shared<RecordedTopic>();
  RecordedTopic& t = *slot;
  t.channel_id = c.id;
  t.topic = c.topic;
  t.channel_metadata = c.metadata;
  t.message_encoding = c.message_encoding;
  if (auto it = c.metadata.find("dds_type"); it != c.metadata.end()) t.type = it->second;
  const auto s = schemas_.find(c.schema_id);
  if (t.type.empty() && s != schemas_.end()) t.type = s->second.name;
  selected_[c.id] = options_.topics.selected(c.topic);
  if (s != schemas_.end()) t.schema = s->second;
  if (!options_.models) {
    t.schema_problem = "not parsed (ReadOptions::models is off)";
  } else if (s == schemas_.end()) {
    t.schema_problem = "no schema recorded for the channel";
  } else if (s->second.encoding != "omgidl") {
    t.schema_problem = "schema encoding '" + s->second.encoding + "' is not omgidl";
  } else {
    try {
      idl::TypeRegistry registry;
      registry.load_text(c.topic + " (schema " + s->second.name + ")",
                          std::string(s->second.data.begin(), s->second.data.end()));
      const idl::TypePtr found = registry.find(t.type);
      if (found) {
        t.model = found;  // shared: it keeps its nested types alive without the registry
      } else {
        t.schema_problem = "the stored schema does not define " + t.type;
      }
    } catch (const Error& e) {
      t.schema_problem = std::string("the stored schema does not parse: ") + e.what();
    }
  }
}

bool RecordingReader::pull() {
  if (exhausted_ || !scanner_.next(batch_)) {
    exhausted_ = true;
    return false;
  }
  for (auto& s : batch_.schemas) schemas_.emplace(s.id, std::move(s));
  for (const auto& c : batch_.channels) add_channel(c);
  last_batch_start_ns_ = batch_.start_time_ns;
  for (const auto& m : batch_.messages) {
    const auto sel = selected_.find(m.channel_id);
    if (sel == selected_.end() || !sel->second) continue;  // not chosen, or its channel is unknown
    if (m.log_time_ns < options_.start_ns || m.log_time_ns >= options_.end_ns) continue;
    heap_.push(Pending{options_.log_time_order ? m.log_time_ns : 0, order_++, m.log_time_ns,
                       topics_.at(m.channel_id), m, batch_.owner});
  }
  return true;
}

bool RecordingReader::next(RecordedMessage& out) {
  // A message may go out once no batch still to come can hold an earlier one: the last batch
  // pulled starts after it (chunks start in non-decreasing time, see the header).
  while (!exhausted_ && (heap_.empty() || (options_.log_time_order && last_batch_start_ns_ <= heap_.top().log_time_ns))) {
    pull();
  }
  if (heap_.empty()) return false;
  const Pending& p = heap_.top();
  out.topic = p.topic;
  out.sequence = p.message.sequence;
  out.log_time_ns = p.log_time_ns;
  out.publish_time_ns = p.message.publish_time_ns;
  out.data = p.message.data;
  out.owner = p.owner;
  heap_.pop();
  return true;
}

MergedReader::MergedReader(const std::vector<std::string>& paths, const ReadOptions& options) {
  for (const auto& p : paths) readers_.push_back(std::make_unique<RecordingReader>(p, options));
  head_.resize(readers_.size());
  live_.resize(readers_.size());
  for (size_t i = 0; i < readers_.size(); ++i) live_[i] = readers_[i]->next(head_[i]);
}

bool MergedReader::next(RecordedMessage& out, size_t* input) {
  size_t best = readers_.size();
  for (size_t i = 0; i < readers_.size(); ++i) {
    if (live_[i] && (best == readers_.size() || head_[i].log_time_ns < head_[best].log_time_ns)) best = i;
  }
  if (best == readers_.size()) return false;
  out = std::move(head_[best]);
  if (input != nullptr) *input = best;
  live_[best] = readers_[best]->next(head_[best]);
  return true;
}

}  // namespace argus::record
