// argus topic info: who writes and reads a topic, with which QoS, and who cannot match whom.
#include <sstream>

#include "common/core/format.hpp"
#include "common/core/utf8.hpp"
#include "common/introspect/observer.hpp"
#include "common/introspect/topic_tools.hpp"

namespace argus::introspect {

int info_topic(const InfoOptions& o, app::ShutdownSignal& shutdown, std::ostream& out) {
  Observer obs(o.domain, "argus-topic-info");
  if (shutdown.wait_for(ms(o.wait_s))) return 0;
  const auto endpoints = obs.monitor.endpoints(o.topic);
  if (endpoints.empty()) {
    std::string known;
    for (const auto& t : obs.monitor.topics()) known += (known.empty() ? "" : ", ") + t.name;
    throw usage_error("no writer or reader of '" + o.topic + "' on domain " + std::to_string(o.domain) +
                      " (listened " + format::fixed(o.wait_s, 1) + " s; topics there: " + (known.empty() ? "none" : known) +
                      ")");
  }
  struct Conflict {
    const dds::EndpointInfo* writer;
    const dds::EndpointInfo* reader;
    std::string why;
  };
  std::vector<Conflict> conflicts;
  for (const auto& w : endpoints) {
    if (!w.writer) continue;
    for (const auto& r : endpoints) {
      if (r.writer) continue;
      if (w.type_name != r.type_name) {
        conflicts.push_back({&w, &r, "TYPE: the writer has " + w.type_name + ", the reader " + r.type_name});
      } else if (auto why = dds::incompatible_policy(w.qos, r.qos)) {
        conflicts.push_back({&w, &r, *why});
      }
    }
  }
  int writers = 0, readers = 0;
  for (const auto& e : endpoints) (e.writer ? writers : readers)++;
  if (o.json) {
    nlohmann::ordered_json j;
    j["topic"] = valid_utf8(o.topic);
    j["type"] = valid_utf8(endpoints.front().type_name);
    j["writers"] = writers;
    j["readers"] = readers;
    j["endpoints"] = nlohmann::ordered_json::array();
    for (const auto& e : endpoints) {
      j["endpoints"].push_back({{"kind", e.writer ? "writer" : "reader"},
                                {"participant", valid_utf8(e.participant)},
                                {"guid", e.guid},
                                {"type", valid_utf8(e.type_name)},
                                {"reliable", e.qos.reliable},
                                {"durability", e.qos.durability},
                                {"deadline_s", e.qos.deadline_s},
                                {"exclusive_ownership", e.qos.exclusive_ownership},
                                {"liveliness", e.qos.liveliness},
                                {"lease_s", e.qos.lease_s},
                                {"data_sharing_announced", e.qos.data_sharing},
                                {"qos", dds::describe(e.qos)}});
    }
    j["incompatible"] = nlohmann::ordered_json::array();
    for (const auto& c : conflicts) {
      j["incompatible"].push_back({{"writer", valid_utf8(c.writer->participant)},
                                   {"reader", valid_utf8(c.reader->participant)},
                                   {"policy", c.why}});
    }
    out << j.dump(2) << "\n";
    return conflicts.empty() ? 0 : 1;
  }
  out << "'" << o.topic << "' (" << endpoints.front().type_name << "): " << writers << " writer(s), " << readers
      << " reader(s)\n";
  for (const auto& e : endpoints) {
    out << "  " << (e.writer ? "writer" : "reader") << " of " << e.participant;
    if (o.verbose) out << "\n      " << dds::describe(e.qos) << "\n      guid " << e.guid;
    out << "\n";
  }
  for (const auto& c : conflicts) {
    out << "warning: the writer of " << c.writer->participant << " and the reader of " << c.reader->participant
        << " cannot match: " << c.why << "\n";
  }
  return conflicts.empty() ? 0 : 1;
}

}  // namespace argus::introspect
