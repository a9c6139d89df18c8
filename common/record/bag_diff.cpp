#include "common/record/bag_diff.hpp"

#include <map>
#include <sstream>

#include "common/core/checksum.hpp"
#include "common/record/mcap_reader.hpp"

namespace argus::record {
namespace {

// Per topic: the FNV-1a of each message's bytes in order (a digest keeps memory small; two
// different payloads with one 64-bit FNV are not a practical concern for a diff tool).
std::map<std::string, std::vector<uint64_t>> digests(const std::string& path, const TopicFilter& filter) {
  std::map<uint16_t, std::string> topics;
  std::map<std::string, std::vector<uint64_t>> out;
  ScanVisitor v;
  v.on_channel = [&](const ChannelRecord& c) {
    topics[c.id] = c.topic;
    if (filter.selected(c.topic)) (void)out[c.topic];
  };
  v.on_message = [&](const MessageView& m) {
    const auto it = topics.find(m.channel_id);
    if (it == topics.end() || !filter.selected(it->second)) return;
    out[it->second].push_back(fnv1a64(m.data));
  };
  (void)scan_mcap(path, v);
  return out;
}

}  // namespace

bool DiffResult::identical() const {
  for (const auto& t : topics) {
    if (!t.identical()) return false;
  }
  return true;
}

DiffResult diff_recordings(const std::string& a, const std::string& b, const TopicFilter& filter) {
  const auto da = digests(a, filter);
  const auto db = digests(b, filter);
  std::map<std::string, TopicDiff> all;
  for (const auto& [topic, d] : da) {
    all[topic].topic = topic;
    all[topic].messages_a = d.size();
  }
  for (const auto& [topic, d] : db) {
    all[topic].topic = topic;
    all[topic].messages_b = d.size();
  }
  DiffResult r;
  for (auto& [topic, t] : all) {
    const auto ia = da.find(topic);
    const auto ib = db.find(topic);
    t.only_in_a = ib == db.end();
    t.only_in_b = ia == da.end();
    if (!t.only_in_a && !t.only_in_b) {
      const size_t n = std::min(ia->second.size(), ib->second.size());
      for (size_t i = 0; i < n; ++i) {
        if (ia->second[i] != ib->second[i]) {
          if (!t.first_difference) t.first_difference = i;
          ++t.differing;
        }
      }
      if (!t.first_difference && ia->second.size() != ib->second.size()) t.first_difference = n;
    }
    r.topics.push_back(t);
  }
  return r;
}

std::string format_diff(const DiffResult& d, const std::string& a, const std::string& b) {
  std::ostringstream out;
  size_t same = 0;
  for (const auto& t : d.topics) {
    if (t.identical()) {
      ++same;
      out << "  same      " << t.topic << " (" << t.messages_a << " messages)\n";
    } else if (t.only_in_a) {
      out << "  only in A " << t.topic << " (" << t.messages_a << " messages)\n";
    } else if (t.only_in_b) {
      out << "  only in B " << t.topic << " (" << t.messages_b << " messages)\n";
    } else {
      out << "  DIFFERENT " << t.topic << ": " << t.messages_a << " vs " << t.messages_b << " messages, "
          << t.differing << " differ, first difference at message " << *t.first_difference << "\n";
    }
  }
  std::ostringstream head;
  head << "A: " << a << "\nB: " << b << "\n"
       << (d.identical() ? "identical: " : "DIFFERENT: ") << same << " of " << d.topics.size()
       << " topics the same\n";
  return head.str() + out.str();
}

}  // namespace argus::record
