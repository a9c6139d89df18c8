#pragma once
// What the `argus topic` tools share (internal to common/introspect): a participant of the
// tool's own that listens to discovery, and waiting for a topic's type.

#include <chrono>
#include <cstdint>
#include <set>
#include <string>

#include "common/core/error.hpp"
#include "common/core/format.hpp"
#include "common/core/time.hpp"
#include "common/dds/discovery.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/security.hpp"

namespace argus::introspect {

// A participant that listens to discovery, for one tool run.
struct Observer {
  explicit Observer(uint32_t domain, const std::string& name)
      : participant([&] {
          dds::ParticipantOptions o;
          o.domain_id = domain;
          o.name = name;
          o.listener = &monitor;
          o.participant_profile = qos::kParticipantUdp;  // a look must never crash the looker
          o.security_identity = dds::resolve_identity("", "tools");  // with a keystore
          return o;
        }()) {}
  dds::DiscoveryMonitor monitor;  // declared first: outlives the participant
  dds::Participant participant;
};

inline std::string join(const std::set<std::string>& s) {
  std::string out;
  for (const auto& x : s) out += (out.empty() ? "" : ", ") + x;
  return out.empty() ? "-" : out;
}

inline std::chrono::milliseconds ms(double s) {
  return std::chrono::milliseconds(static_cast<int64_t>(s * 1000.0));
}

/// The type of `topic` from its first writer (or, with `readers_too`, any endpoint). Throws
/// argus::Error (runtime) naming the domain when none appears within `wait_s`.
inline std::string wait_for_type(Observer& obs, const std::string& topic, double wait_s, bool readers_too = false) {
  const auto type = readers_too ? obs.monitor.wait_for_type(topic, ms(wait_s)) : obs.monitor.wait_for_writer(topic, ms(wait_s));
  if (!type) {
    throw runtime_error(std::string("no ") + (readers_too ? "writer or reader" : "writer") + " of '" + topic +
                        "' appeared on domain " + std::to_string(obs.participant.domain_id()) + " within " +
                        std::to_string(static_cast<int>(wait_s)) + " s (see `argus topic list`)");
  }
  return *type;
}

}  // namespace argus::introspect
