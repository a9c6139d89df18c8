#pragma once
// Which local endpoints have discovered a compatible remote peer but never matched it, as pure
// bookkeeping (issue 22 §2). Fast DDS 2.9.1 with DDS Security can lose one endpoint pair's
// key material (crypto tokens) after authentication: discovery reports the peer, the match
// never completes, and a lockstep run waits for ever at its first step. The participant
// (participant.cpp) feeds this from its discovery and matching callbacks, asks `overdue()`
// now and then, logs each pair with both GUIDs and re-creates the local endpoint when that
// loses nothing (it has carried no sample yet).
//
// A pair counts only when the two could match: same topic and type, a writer and a reader,
// and the reader asks no more than the writer offers (reliability, durability; the policies
// argus profiles set). Anything else never matches by design and is no fault.

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace argus::dds {

struct EndpointInfo {
  std::string guid;         ///< as Fast DDS prints it
  std::string participant;  ///< the GUID prefix of its participant
  std::string topic;
  std::string type;
  bool writer = false;
  bool reliable = false;    ///< RELIABLE (else BEST_EFFORT)
  int durability = 0;       ///< VOLATILE 0, TRANSIENT_LOCAL 1, TRANSIENT 2, PERSISTENT 3
};

/// True when a writer and a reader described so could match (the order does not matter).
[[nodiscard]] bool could_match(const EndpointInfo& a, const EndpointInfo& b);

class MatchWatch {
 public:
  using Clock = std::chrono::steady_clock;

  /// A pair is overdue once its peer has been known for `bound` without a match.
  explicit MatchWatch(Clock::duration bound) : bound_(bound) {}

  void local_added(const EndpointInfo& local, Clock::time_point now);
  void local_removed(const std::string& guid);
  /// A remote endpoint discovered (or its QoS changed) at `now`.
  void remote_discovered(const EndpointInfo& remote, Clock::time_point now);
  void remote_removed(const std::string& guid);
  /// Every endpoint of a remote participant that is gone.
  void participant_removed(const std::string& prefix);
  /// The local endpoint `local` matched (`matched` true) or unmatched the remote `remote`.
  void on_match(const std::string& local, const std::string& remote, bool matched);

  struct Pending {
    EndpointInfo local, remote;
    Clock::duration waited{};
  };
  /// Pairs that could match, are not matched, and whose peer has been known for `bound` or
  /// longer; each is returned once (until its endpoints change).
  [[nodiscard]] std::vector<Pending> overdue(Clock::time_point now);
  /// Compatible pairs not matched now, however young; those of `local` only when not empty.
  [[nodiscard]] size_t unmatched(const std::string& local = {}) const;

 private:
  struct Known {
    EndpointInfo info;
    Clock::time_point since;
  };
  [[nodiscard]] bool is_matched(const std::string& local, const std::string& remote) const;

  Clock::duration bound_;
  std::map<std::string, Known> locals_, remotes_;                // by guid
  std::set<std::pair<std::string, std::string>> matched_;        // (local, remote)
  std::set<std::pair<std::string, std::string>> reported_;       // (local, remote)
};

}  // namespace argus::dds
