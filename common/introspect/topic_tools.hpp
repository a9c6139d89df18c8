#pragma once
// `argus topic list | echo | hz`: looking at a running system from the outside. Each tool
// joins the domain with its own participant, learns topics and types from discovery, and
// takes samples raw (any type) with best-effort readers that never slow a writer down.

#include <chrono>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "common/app/shutdown.hpp"
#include "common/idl/cdr_json.hpp"

namespace argus::dds {
struct SampleMeta;
}

namespace argus::introspect {

/// One topic of a running system, taken raw: joins `domain` with a participant of its own,
/// learns the topic's type from its first writer's discovery, and takes the samples with a
/// best-effort reader that never slows a writer down. `argus topic echo | hz` and the Python
/// `argus.Subscriber` read with it.
class TopicTap {
 public:
  /// Throws argus::Error (runtime) when no writer of `topic` appears within `wait_s`.
  TopicTap(uint32_t domain, const std::string& topic, double wait_s, const std::string& name,
           size_t queue_capacity = 256);
  ~TopicTap();
  TopicTap(const TopicTap&) = delete;
  TopicTap& operator=(const TopicTap&) = delete;
  [[nodiscard]] const std::string& type_name() const;
  /// The next sample's CDR bytes (encapsulation header included); false when none came
  /// within `timeout`.
  bool take(std::vector<uint8_t>& bytes, std::chrono::milliseconds timeout, dds::SampleMeta* meta = nullptr);
  /// Samples missed: dropped from the queue (taken more slowly than they came) or lost by DDS.
  [[nodiscard]] uint64_t lost() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ListOptions {
  uint32_t domain = 0;
  double wait_s = 2.0;  ///< how long to listen to discovery
  bool json = false;
};
/// Prints the topics with their types, writers and readers. Returns the exit code.
int list_topics(const ListOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

struct EchoOptions {
  uint32_t domain = 0;
  std::string topic;
  uint64_t count = 0;        ///< exit after this many messages (0 = until a signal)
  double wait_s = 10.0;      ///< how long to wait for a writer of the topic
  idl::JsonOptions json;
  std::string field;         ///< print only this field ("header.stamp_ns", "tracks[0].id")
  bool csv = false;          ///< flat columns with a header line instead of JSON
  bool no_arrays = false;    ///< leave arrays and byte sequences out
};
/// Prints each message of `topic` as one line of JSON (or CSV). Throws argus::Error when no
/// writer appears or the field is not one of the type's.
int echo_topic(const EchoOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

struct HzOptions {
  uint32_t domain = 0;
  std::string topic;
  size_t window = 100;
  double print_period_s = 1.0;
  uint64_t count = 0;    ///< exit after this many messages (0 = until a signal)
  double wait_s = 10.0;
};
/// Prints the rate of `topic` every print period. Exit code 1 if no writer appeared.
int hz_topic(const HzOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

struct PubOptions {
  uint32_t domain = 0;
  std::string topic;
  std::string sample;        ///< JSON or YAML flow text of the sample
  std::string type;          ///< "" = learn it from discovery (a writer or reader of the topic)
  double rate_hz = 1.0;
  bool once = false;         ///< one sample, acknowledged, then exit
  uint64_t count = 0;        ///< exit after this many (0 = until a signal; --once = 1)
  int wait_matched = -1;     ///< readers to wait for before the first sample (-1: 1 with --once, else 0)
  double wait_s = 10.0;      ///< how long to wait for the type and the readers
};
/// Publishes a sample of any IDL type, given as field values, through a reliable
/// transient-local writer (every reader kind matches). Throws argus::Error (usage) naming the
/// field that does not fit the type.
int pub_topic(const PubOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

struct InfoOptions {
  uint32_t domain = 0;
  std::string topic;
  bool verbose = false;      ///< every writer and reader with its QoS
  bool json = false;
  double wait_s = 2.0;       ///< how long to listen to discovery
};
/// The topic's type, writers and readers (with -v their QoS), and every writer-reader pair
/// that cannot match with the policy why. Exit code 1 when such a pair exists, 0 otherwise.
int info_topic(const InfoOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

struct StatsOptions {
  uint32_t domain = 0;
  std::string topic;
  size_t window = 100;
  double print_period_s = 1.0;
  uint64_t count = 0;        ///< exit after this many messages (0 = until a signal)
  double wait_s = 10.0;
  bool json = false;         ///< one JSON object per print
};
/// `argus topic delay`: per print, the latency from the sample's header stamp to its receipt
/// and from the writer's write to its receipt (DDS source timestamp), mean/min/max/std over the
/// window. Stamps in simulation time (lockstep) are named as such instead of a delay.
int delay_topic(const StatsOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);
/// `argus topic bw`: bytes per second and sample sizes (mean/min/max) over the window.
int bw_topic(const StatsOptions& options, app::ShutdownSignal& shutdown, std::ostream& out);

struct SnapshotRequest {
  uint32_t domain = 0;
  std::string recorder;       ///< "" = every recorder in snapshot mode
  std::string reason = "argus bag snapshot";
  double wait_s = 5.0;        ///< for a recorder to match
};
/// `argus bag snapshot`: a RecordTrigger on system/record_trigger, acknowledged. Throws
/// argus::Error (runtime) when no recorder listens.
int request_snapshot(const SnapshotRequest& request, std::ostream& out);

}  // namespace argus::introspect
