#include "common/dds/discovery.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <algorithm>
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

double seconds(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return -1;
  return static_cast<double>(d.seconds) + static_cast<double>(d.nanosec) * 1e-9;
}

// The announced QoS of a writer's or reader's proxy (WriterQos and ReaderQos share these).
template <typename Qos>
EndpointQos summary(const Qos& q) {
  namespace fd = eprosima::fastdds::dds;
  EndpointQos e;
  e.reliable = q.m_reliability.kind == fd::RELIABLE_RELIABILITY_QOS;
  e.durability = static_cast<int>(q.m_durability.kind);
  e.deadline_s = seconds(q.m_deadline.period);
  e.exclusive_ownership = q.m_ownership.kind == fd::EXCLUSIVE_OWNERSHIP_QOS;
  e.liveliness = static_cast<int>(q.m_liveliness.kind);
  e.lease_s = seconds(q.m_liveliness.lease_duration);
  // Announced only when on, with the domain ids it shares: a proxy without them is off (its
  // default-constructed policy reads AUTOMATIC).
  e.data_sharing = q.data_sharing.kind() != fd::DataSharingKind::OFF && !q.data_sharing.domain_ids().empty();
  for (const auto& p : q.m_partition) e.partitions.emplace_back(p.name());
  return e;
}

const char* durability_name(int d) {
  static const char* names[] = {"volatile", "transient_local", "transient", "persistent"};
  return d >= 0 && d < 4 ? names[d] : "?";
}
const char* liveliness_name(int l) {
  static const char* names[] = {"automatic", "manual_by_participant", "manual_by_topic"};
  return l >= 0 && l < 3 ? names[l] : "?";
}
std::string duration_text(double s) { return s < 0 ? "infinite" : to_text(s) + " s"; }

bool partitions_meet(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  // No partition = the default partition "" (DDS 1.4 §2.2.3.13). Exact names only: argus uses
  // no wildcards.
  const std::vector<std::string> none{""};
  const auto& x = a.empty() ? none : a;
  const auto& y = b.empty() ? none : b;
  for (const auto& p : x) {
    if (std::find(y.begin(), y.end(), p) != y.end()) return true;
  }
  return false;
}
}  // namespace

std::optional<std::string> incompatible_policy(const EndpointQos& w, const EndpointQos& r) {
  if (r.reliable && !w.reliable) return "RELIABILITY: the reader asks reliable, the writer offers best effort";
  if (r.durability > w.durability) {
    return std::string("DURABILITY: the reader asks ") + durability_name(r.durability) + ", the writer offers " +
           durability_name(w.durability);
  }
  if (r.deadline_s >= 0 && (w.deadline_s < 0 || w.deadline_s > r.deadline_s)) {
    return "DEADLINE: the reader asks a sample every " + duration_text(r.deadline_s) + ", the writer offers " +
           duration_text(w.deadline_s);
  }
  if (r.exclusive_ownership != w.exclusive_ownership) {
    return std::string("OWNERSHIP: the reader asks ") + (r.exclusive_ownership ? "exclusive" : "shared") +
           ", the writer offers " + (w.exclusive_ownership ? "exclusive" : "shared");
  }
  if (r.liveliness > w.liveliness) {
    return std::string("LIVELINESS: the reader asks ") + liveliness_name(r.liveliness) + ", the writer offers " +
           liveliness_name(w.liveliness);
  }
  if (r.lease_s >= 0 && (w.lease_s < 0 || w.lease_s > r.lease_s)) {
    return "LIVELINESS lease: the reader asks " + duration_text(r.lease_s) + ", the writer offers " +
           duration_text(w.lease_s);
  }
  if (!partitions_meet(w.partitions, r.partitions)) return "PARTITION: no partition in common";
  return std::nullopt;
}

std::string describe(const EndpointQos& q) {
  std::string s = q.reliable ? "reliable" : "best_effort";
  s += std::string(", ") + durability_name(q.durability);
  if (q.deadline_s >= 0) s += ", deadline " + duration_text(q.deadline_s);
  s += q.exclusive_ownership ? ", exclusive ownership" : ", shared ownership";
  s += std::string(", liveliness ") + liveliness_name(q.liveliness);
  if (q.lease_s >= 0) s += " lease " + duration_text(q.lease_s);
  if (q.data_sharing) s += ", data sharing announced";
  for (const auto& p : q.partitions) s += ", partition '" + p + "'";
  return s;
}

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
         info.info.m_qos.m_durability.kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS,
         summary(info.info.m_qos));
}

void DiscoveryMonitor::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                               rtps::ReaderDiscoveryInfo&& info) {
  update(info.info, /*writer=*/false, info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER, false,
         summary(info.info.m_qos));
}

template <typename ProxyData>
void DiscoveryMonitor::update(const ProxyData& data, bool writer, bool removed, bool keeps_history,
                              const EndpointQos& qos) {
  const std::string guid = to_text(data.guid());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (removed) {
      endpoints_.erase(guid);
    } else {
      endpoints_[guid] = {data.topicName().to_string(), data.typeName().to_string(),
                          to_text(data.guid().guidPrefix), writer, keeps_history, qos};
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

std::optional<std::string> DiscoveryMonitor::wait_for_type(const std::string& topic,
                                                           std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<std::string> type;
  changed_.wait_for(lock, timeout, [&] {
    for (const auto& [guid, e] : endpoints_) {
      if (e.topic == topic) {
        type = e.type_name;
        return true;
      }
    }
    return false;
  });
  return type;
}

std::vector<EndpointInfo> DiscoveryMonitor::endpoints(const std::string& topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<EndpointInfo> out;
  for (const bool writers : {true, false}) {
    for (const auto& [guid, e] : endpoints_) {
      if (e.topic != topic || e.writer != writers) continue;
      out.push_back({guid, e.topic, e.type_name, participant_name_locked(e.participant), e.writer, e.qos});
    }
  }
  return out;
}

std::vector<std::string> DiscoveryMonitor::participants() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [prefix, name] : participants_) out.push_back(name.empty() ? prefix : name);
  return out;
}

}  // namespace argus::dds
