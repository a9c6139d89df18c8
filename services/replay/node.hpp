#pragma once
// argus-play's DDS node: reads one or several recordings front to back (streaming, a chunk or
// two of each at a time, merged in log-time order) and republishes each selected message's
// bytes verbatim through a raw writer of its topic and type, paced by the recorded log times,
// with a simulation clock on system/clock.

#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "argus/msg/systemPubSubTypes.h"
#include "common/app/shutdown.hpp"
#include "common/core/topic_filter.hpp"
#include "common/dds/discovery.hpp"
#include "common/dds/lockstep_master.hpp"
#include "common/dds/raw_type.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/record/mcap_reader.hpp"
#include "replay.pb.h"
#include "services/replay/core/playback_clock.hpp"
#include "services/replay/core/playback_control.hpp"

namespace argus::replay {

struct PlaySummary {
  uint64_t published = 0;
  uint64_t skipped = 0;      ///< outside the selection, offset or duration
  uint64_t failed = 0;       ///< writes DDS refused
  uint64_t loops = 0;
  double elapsed_s = 0;
  std::map<std::string, uint64_t> per_topic;
  std::vector<std::string> problems;  ///< from the reader: damaged parts skipped
  uint64_t step_reports = 0;          ///< lockstep: StepDone reports received
  uint64_t time_steps_back = 0;       ///< the recorded time went back > 1 s (clock rebased)
  std::string failure;                ///< why the replay stopped early (exit 1); empty if it did not
};

[[nodiscard]] std::string format_summary(const PlaySummary& s);

class ReplayNode {
 public:
  ReplayNode(const config::ReplayConfig& cfg, uint32_t domain, app::ShutdownSignal& shutdown);
  ~ReplayNode();
  PlaySummary run();

 private:
  /// The writer of a recorded topic, made on first sight; null when the topic is not selected,
  /// has no DDS type or is not CDR (warned once).
  dds::RawWriter* writer_for(const std::string& topic, const std::string& type, const std::string& encoding);
  [[nodiscard]] std::vector<std::string> inputs() const;
  void play_once(PlaySummary& s);
  /// Lockstep: waits for every required service to be READY and its readers to be matched,
  /// and learns which replayed topics each one reads. Returns an error text, empty if ready.
  std::string start_lockstep();
  /// Reads control commands (pause, resume, step) from stdin until stop_control_.
  void read_control();
  void publish_clock(int64_t stamp_ns);

  config::ReplayConfig cfg_;
  app::ShutdownSignal& shutdown_;
  TopicFilter filter_;
  PlaybackControl control_;
  dds::DiscoveryMonitor monitor_;        // before the participant that calls it
  dds::Participant typed_participant_;   // status, clock, lockstep
  dds::StatusPublisher status_;
  std::unique_ptr<dds::Writer<msg::ClockPubSubType>> clock_writer_;
  std::unique_ptr<dds::LockstepMaster> lockstep_;  // null: not in lockstep
  msg::Clock clock_msg_;
  dds::Participant raw_participant_;     // raw writers of the recorded types
  std::map<std::string, std::unique_ptr<dds::RawWriter>> writers_;  // by topic (null: not replayed)
  std::map<std::string, std::string> types_;                         // by topic: the first file's
  std::atomic<bool> stop_control_{false};
  std::thread control_thread_;
};

}  // namespace argus::replay
