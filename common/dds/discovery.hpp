#pragma once
// What DDS discovery tells about the domain: topics with their type names, writers, readers and
// the participants (processes) behind them. The launcher uses it for readiness, `argus topic`
// for people, the recorder to find topics as they appear.
//
// Pass it as ParticipantOptions::listener: it is installed with StatusMask::none(), so the
// readers of the participant keep their own on_data_available (notes: a participant listener
// with StatusMask::all() swallows them; discovery callbacks arrive either way).

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace argus::dds {

struct TopicInfo {
  std::string name;
  std::string type_name;
  std::set<std::string> writer_participants;  ///< participant names of the writers
  std::set<std::string> reader_participants;
  int writers = 0;
  int readers = 0;
  /// Every writer keeps history for late joiners (durability TRANSIENT_LOCAL or stronger): a
  /// reader may ask for it. False when any writer is VOLATILE (a TRANSIENT_LOCAL reader
  /// would not match it).
  bool writers_keep_history = false;
};

/// The QoS an endpoint announces in discovery, the policies that decide matching (DDS 1.4
/// §2.2.3, "RxO": requested by the reader, offered by the writer) and what a person asks about.
struct EndpointQos {
  bool reliable = false;
  int durability = 0;            ///< 0 VOLATILE, 1 TRANSIENT_LOCAL, 2 TRANSIENT, 3 PERSISTENT
  double deadline_s = -1;        ///< -1 = infinite
  bool exclusive_ownership = false;
  int liveliness = 0;            ///< 0 AUTOMATIC, 1 MANUAL_BY_PARTICIPANT, 2 MANUAL_BY_TOPIC
  double lease_s = -1;           ///< -1 = infinite
  /// Fast DDS data sharing announced in discovery (with the domain ids it shares). Fast DDS 2.9
  /// does not announce every writer that uses it (a camera's AUTOMATIC image writer shows
  /// none): false means "not announced", not "off".
  bool data_sharing = false;
  std::vector<std::string> partitions;
};

/// The first policy by which a writer offering `w` and a reader requesting `r` (same topic and
/// type) cannot match, with what each side has; nullopt when they can. Partitions count: two
/// endpoints with no partition in common never match.
[[nodiscard]] std::optional<std::string> incompatible_policy(const EndpointQos& w, const EndpointQos& r);
/// "reliable, transient_local, deadline 0.1 s, ..." for a listing.
[[nodiscard]] std::string describe(const EndpointQos& q);

struct EndpointInfo {
  std::string guid;
  std::string topic, type_name;
  std::string participant;  ///< the participant's name (its guid prefix until the name is known)
  bool writer = false;
  EndpointQos qos;
};

class DiscoveryMonitor : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

  /// Topics seen so far with at least one live writer or reader, by name.
  [[nodiscard]] std::vector<TopicInfo> topics() const;
  /// Type name of `topic` once a writer of it is known; waits up to `timeout`.
  [[nodiscard]] std::optional<std::string> wait_for_writer(const std::string& topic,
                                                           std::chrono::milliseconds timeout) const;
  /// Type name of `topic` once any writer or reader of it is known; waits up to `timeout`.
  [[nodiscard]] std::optional<std::string> wait_for_type(const std::string& topic,
                                                         std::chrono::milliseconds timeout) const;
  /// The remote writers and readers of `topic`, writers first.
  [[nodiscard]] std::vector<EndpointInfo> endpoints(const std::string& topic) const;
  /// Names of the remote participants alive now.
  [[nodiscard]] std::vector<std::string> participants() const;

 private:
  struct Endpoint {
    std::string topic;
    std::string type_name;
    std::string participant;  // guid prefix as text until the participant's name is known
    bool writer = false;
    bool keeps_history = false;  // writers: durability above VOLATILE
    EndpointQos qos;
  };
  [[nodiscard]] std::string participant_name_locked(const std::string& prefix) const;
  /// Records (or forgets) a remote writer or reader from its proxy data.
  template <typename ProxyData>
  void update(const ProxyData& data, bool writer, bool removed, bool keeps_history, const EndpointQos& qos);

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, std::string> participants_;  // guid prefix -> name
  std::map<std::string, Endpoint> endpoints_;        // endpoint guid -> endpoint
};

}  // namespace argus::dds
