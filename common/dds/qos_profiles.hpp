#pragma once
// Names of the QoS profiles in deploy/profiles/argus_default.xml. Code picks a profile by
// name; the QoS values themselves live only in the XML (DESIGN.md rule 4).

namespace argus::qos {

inline constexpr const char* kParticipant = "argus_participant";
/// Loopback UDP only (no shared memory): supervisors and tools that must survive a peer's
/// kill -9 inside a Fast DDS shared-memory lock.
inline constexpr const char* kParticipantUdp = "argus_participant_udp";
/// Images and other large samples for live consumers (reliable, keep-last, data-sharing).
inline constexpr const char* kImageStream = "image_stream";
/// Small periodic data: state, commands, tracks.
inline constexpr const char* kStateStream = "state_stream";
/// ServiceStatus heartbeat: transient-local, liveliness lease.
inline constexpr const char* kStatus = "status";
/// Recorder, replay, lockstep: reliable keep-all.
inline constexpr const char* kLossless = "lossless";
/// Lossless reader that also asks writers for the history they keep (recorder, for topics
/// whose writers are all TRANSIENT_LOCAL: the frames sent before it matched).
inline constexpr const char* kLosslessHistory = "lossless_history";
/// Replay writers: reliable, transient local, keep-last 64 (every reader kind matches).
inline constexpr const char* kReplay = "replay";
/// Readers that only look (launcher readiness, `argus topic hz`): best effort, so they match
/// every writer and never slow one down.
inline constexpr const char* kMonitor = "monitor";

}  // namespace argus::qos
