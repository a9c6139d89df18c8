#include "common/dds/match_watch.hpp"

#include <algorithm>

namespace argus::dds {

bool could_match(const EndpointInfo& a, const EndpointInfo& b) {
  if (a.writer == b.writer || a.topic != b.topic || a.type != b.type) return false;
  const EndpointInfo& w = a.writer ? a : b;
  const EndpointInfo& r = a.writer ? b : a;
  // DDS 1.4 §2.2.3: requested <= offered, per policy.
  if (r.reliable && !w.reliable) return false;
  return r.durability <= w.durability;
}

void MatchWatch::local_added(const EndpointInfo& local, Clock::time_point now) {
  locals_[local.guid] = {local, now};
}

void MatchWatch::local_removed(const std::string& guid) {
  locals_.erase(guid);
  std::erase_if(matched_, [&](const auto& p) { return p.first == guid; });
  std::erase_if(reported_, [&](const auto& p) { return p.first == guid; });
}

void MatchWatch::remote_discovered(const EndpointInfo& remote, Clock::time_point now) {
  auto [it, fresh] = remotes_.try_emplace(remote.guid, Known{remote, now});
  if (!fresh) it->second.info = remote;  // a QoS change: still known since its discovery
}

void MatchWatch::remote_removed(const std::string& guid) {
  remotes_.erase(guid);
  std::erase_if(matched_, [&](const auto& p) { return p.second == guid; });
  std::erase_if(reported_, [&](const auto& p) { return p.second == guid; });
}

void MatchWatch::participant_removed(const std::string& prefix) {
  std::vector<std::string> gone;
  for (const auto& [guid, known] : remotes_) {
    if (known.info.participant == prefix) gone.push_back(guid);
  }
  for (const auto& guid : gone) remote_removed(guid);
}

void MatchWatch::on_match(const std::string& local, const std::string& remote, bool matched) {
  if (matched) {
    matched_.emplace(local, remote);
  } else {
    matched_.erase({local, remote});
  }
}

bool MatchWatch::is_matched(const std::string& local, const std::string& remote) const {
  return matched_.count({local, remote}) != 0;
}

std::vector<MatchWatch::Pending> MatchWatch::overdue(Clock::time_point now) {
  std::vector<Pending> out;
  for (const auto& [lg, l] : locals_) {
    for (const auto& [rg, r] : remotes_) {
      if (!could_match(l.info, r.info) || is_matched(lg, rg) || reported_.count({lg, rg}) != 0) continue;
      // Known to both sides for `bound`: the later of the two discoveries starts the clock.
      const Clock::duration waited = now - std::max(l.since, r.since);
      if (waited < bound_) continue;
      reported_.emplace(lg, rg);
      out.push_back({l.info, r.info, waited});
    }
  }
  return out;
}

size_t MatchWatch::unmatched(const std::string& local) const {
  size_t n = 0;
  for (const auto& [lg, l] : locals_) {
    if (!local.empty() && lg != local) continue;
    for (const auto& [rg, r] : remotes_) {
      if (could_match(l.info, r.info) && !is_matched(lg, rg)) ++n;
    }
  }
  return n;
}

}  // namespace argus::dds
