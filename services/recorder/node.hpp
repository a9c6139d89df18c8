#pragma once
// argus-record's DDS node: discovers topics as they appear, takes their samples raw through
// reliable keep-all readers, and writes them to MCAP with the type's IDL as schema.

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/app/shutdown.hpp"
#include "common/dds/discovery.hpp"
#include "common/dds/raw_type.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/idl/idl_types.hpp"
#include "common/record/mcap_writer.hpp"
#include "recorder.pb.h"
#include "argus/msg/recordPubSubTypes.h"
#include "common/core/time.hpp"
#include "common/core/topic_filter.hpp"
#include "common/dds/reader.hpp"
#include "services/recorder/core/snapshot_buffer.hpp"

namespace argus::recorder {

struct TopicSummary {
  std::string topic, type;
  uint64_t stored = 0;
  uint64_t lost = 0;   ///< dropped from a full queue or reported lost by DDS
  uint64_t bytes = 0;
};

struct RecordSummary {
  std::vector<std::string> files;
  std::vector<TopicSummary> topics;
  double elapsed_s = 0;
  uint64_t bytes_written = 0;
  uint64_t clock_steps = 0;  ///< steps of the wall clock while recording (log times do not step)
  std::string error;   ///< set when writing failed (disk full ...)
};

/// "<stem>_<NNN><ext>" for part `index` when splitting, `output` itself otherwise.
[[nodiscard]] std::string part_path(const std::string& output, int index, bool splitting);
/// "<stem>_snapshot_<NNN><ext>": the file of snapshot `index`.
[[nodiscard]] std::string snapshot_path(const std::string& output, int index);

/// The table printed at the end of a recording.
[[nodiscard]] std::string format_summary(const RecordSummary& s);

class RecorderNode {
 public:
  /// `snapshot_signal` (may be null): a signal that asks for a snapshot in snapshot mode.
  RecorderNode(const config::RecorderConfig& cfg, uint32_t domain, app::ShutdownSignal& shutdown,
               app::SignalEvent* snapshot_signal = nullptr);
  ~RecorderNode();
  /// Records until a stop signal (or a write failure).
  RecordSummary run();

 private:
  struct Subscription {
    std::string type;
    idl::TypePtr idl;  // null when the type is not in the installed IDL
    std::unique_ptr<dds::RawReader> reader;
    int channel = -1;  // MCAP channel in the current file
    uint32_t sequence = 0;
    TopicSummary summary;
  };
  void discover();
  size_t drain();
  void open_file(const std::string& path);
  /// `stored`: per-topic counts of this file (snapshots); default: every sample so far.
  void close_file(const std::map<std::string, uint64_t>* stored = nullptr);
  void write_snapshot(const std::string& reason);
  [[nodiscard]] bool snapshot_mode() const { return cfg_.snapshot_s() > 0; }
  int channel_for(const std::string& topic, Subscription& sub);

  config::RecorderConfig cfg_;
  app::ShutdownSignal& shutdown_;
  TopicFilter filter_;
  idl::TypeRegistry registry_;
  dds::DiscoveryMonitor monitor_;           // outlives the participant it listens to
  dds::Participant status_participant_;     // typed status writer
  dds::StatusPublisher status_;
  dds::Participant raw_participant_;        // raw readers (one type support per type name)
  std::map<std::string, Subscription> subs_;
  app::SignalEvent* snapshot_signal_ = nullptr;
  std::unique_ptr<dds::Reader<msg::RecordTriggerPubSubType>> trigger_;  // snapshot mode only
  std::unique_ptr<SnapshotBuffer> buffer_;
  int snapshots_ = 0;
  std::unique_ptr<record::McapWriter> writer_;
  std::map<std::string, uint16_t> schema_ids_;  // per file
  int part_ = 0;
  std::chrono::steady_clock::time_point file_started_{};
  RecordSummary summary_;
  // Log times are the wall clock at the start plus monotonic time (they never step, so a
  // replay paces and orders truly); steps of the wall clock are watched and written to the
  // file's metadata (clock_step.<n>), where `argus bag info` shows them.
  time::SteadyWallClock log_clock_;
  time::WallClock wall_watch_;
  std::vector<std::pair<int64_t, int64_t>> file_steps_;  // (log time, step) in this file

};

}  // namespace argus::recorder
