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
  /// Names of the remote participants alive now.
  [[nodiscard]] std::vector<std::string> participants() const;

 private:
  struct Endpoint {
    std::string topic;
    std::string type_name;
    std::string participant;  // guid prefix as text until the participant's name is known
    bool writer = false;
    bool keeps_history = false;  // writers: durability above VOLATILE
  };
  [[nodiscard]] std::string participant_name_locked(const std::string& prefix) const;
  /// Records (or forgets) a remote writer or reader from its proxy data.
  template <typename ProxyData>
  void update(const ProxyData& data, bool writer, bool removed, bool keeps_history);

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, std::string> participants_;  // guid prefix -> name
  std::map<std::string, Endpoint> endpoints_;        // endpoint guid -> endpoint
};

}  // namespace argus::dds
