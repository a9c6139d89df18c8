// argus bag snapshot: asks the recorders in snapshot mode to write what they hold.
#include "argus/msg/recordPubSubTypes.h"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "common/introspect/observer.hpp"
#include "common/introspect/topic_tools.hpp"

namespace argus::introspect {
using namespace std::chrono_literals;

int request_snapshot(const SnapshotRequest& o, std::ostream& out) {
  Observer obs(o.domain, "argus-bag-snapshot");
  dds::Writer<msg::RecordTriggerPubSubType> writer(obs.participant, topics::kRecordTrigger, qos::kStateStream);
  if (!writer.wait_for_matched(1, ms(o.wait_s))) {
    throw runtime_error("no recorder listens on '" + std::string(topics::kRecordTrigger) + "' of domain " +
                        std::to_string(o.domain) + " within " + format::fixed(o.wait_s, 1) +
                        " s (start one with argus-record --snapshot-seconds S)");
  }
  msg::RecordTrigger t;
  t.header().stamp_ns(time::wall_clock_ns());
  t.recorder(o.recorder);
  t.reason(o.reason);
  if (!writer.write(t)) throw runtime_error("writing the record trigger failed");
  const bool acked = writer.wait_for_acknowledgments(5s);
  out << "asked " << (o.recorder.empty() ? std::string("every recorder") : "recorder '" + o.recorder + "'")
      << " on domain " << o.domain << " for a snapshot (" << o.reason << ")" << (acked ? "" : "; not acknowledged")
      << "\n";
  return acked ? 0 : 1;
}

}  // namespace argus::introspect
