#include "common/dds/discovery.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <sstream>

namespace argus::dds {
namespace rtps = eprosima::fastrtps::rtps;

namespace {
template <typename T>
std::string to_text(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
}  // namespace

void DiscoveryMonitor::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                rtps::ParticipantDiscoveryInfo&& info) {
  const std::string prefix = to_text(info.info.m_guid.guidPrefix);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    using S = rtps::ParticipantDiscoveryInfo;
    if (info.status == S::DISCOVERED_PARTICIPANT || info.status == S::CHANGED_QOS_PARTICIPANT) {
      participants_[prefix] = info.info.m_participantName.to_string();
    } else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      participants_.erase(prefix);
      // Its endpoints are gone with it, even if their own removal is never announced.
      for (auto it = endpoints_.begin(); it != endpoints_.end();) {
        it = it->first.rfind(prefix, 0) == 0 ? endpoints_.erase(it) : std::next(it);
      }
    }
  }
  changed_.notify_all();
}

void DiscoveryMonitor::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                              rtps::WriterDiscoveryInfo&& info) {
  update(info.info, /*writer=*/true, info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER,
         info.info.m_qos.m_durability.kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS);
}

void DiscoveryMonitor::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                               rtps::ReaderDiscoveryInfo&& info) {
  update(info.info, /*writer=*/false, info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER, false);
}

template <typename ProxyData>
void DiscoveryMonitor::update(const ProxyData& data, bool writer, bool removed,
                              bool keeps_history) {
  const std::string guid = to_text(data.guid());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (removed) {
      endpoints_.erase(guid);
    } else {
      endpoints_[guid] = {data.topicName().to_string(), data.typeName().to_string(),
                          to_text(data.guid().guidPrefix), writer, keeps_history};
    }
  }
  changed_.notify_all();
}

std::string DiscoveryMonitor::participant_name_locked(const std::string& prefix) const {
  const auto it = participants_.find(prefix);
  return it == participants_.end() || it->second.empty() ? prefix : it->second;
}

std::vector<TopicInfo> DiscoveryMonitor::topics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, TopicInfo> by_name;
  for (const auto& [guid, e] : endpoints_) {
    TopicInfo& t = by_name[e.topic];
    t.name = e.topic;
    if (t.type_name.empty() || e.writer) t.type_name = e.type_name;
    const std::string who = participant_name_locked(e.participant);
    if (e.writer) {
      t.writers_keep_history = (t.writers == 0 || t.writers_keep_history) && e.keeps_history;
      ++t.writers;
      t.writer_participants.insert(who);
    } else {
      ++t.readers;
      t.reader_participants.insert(who);
    }
  }
  std::vector<TopicInfo> out;
  for (auto& [name, t] : by_name) out.push_back(std::move(t));
  return out;
}

std::optional<std::string> DiscoveryMonitor::wait_for_writer(
    const std::string& topic, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<std::string> type;
  changed_.wait_for(lock, timeout, [&] {
    for (const auto& [guid, e] : endpoints_) {
      if (e.writer && e.topic == topic) {
        type = e.type_name;
        return true;
      }
    }
    return false;
  });
  return type;
}

std::vector<std::string> DiscoveryMonitor::participants() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [prefix, name] : participants_) out.push_back(name.empty() ? prefix : name);
  return out;
}

}  // namespace argus::dds
