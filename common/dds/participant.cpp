#include "common/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <unistd.h>

#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>
#include <typeinfo>

#include "common/core/error.hpp"
#include "common/core/install_paths.hpp"
#include "common/core/log.hpp"
#include "common/core/format.hpp"
#include "common/dds/match_watch.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/security.hpp"
#include "common/dds/writer.hpp"

namespace argus::dds {
namespace fs = std::filesystem;

namespace {

constexpr uint32_t kMaxDomainId = 232;  // Fast DDS: "Calculated port number is too high" above

std::mutex g_profiles_mutex;
std::string g_loaded_profiles;  // guarded by g_profiles_mutex: the XML file loaded, if any

void load_profiles_once(const std::string& file) {
  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  if (g_loaded_profiles == file) return;
  if (!g_loaded_profiles.empty()) {
    throw usage_error("DDS profile '" + file + "' requested, but '" + g_loaded_profiles +
                      "' is already loaded in this process");
  }
  if (!fs::exists(file)) {
    throw usage_error("DDS profile file '" + file +
                      "' not found: set dds.profiles_file or ARGUS_DDS_PROFILES");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw usage_error("DDS profile file '" + file + "' is not a valid Fast DDS XML profile");
  }
  // QoS asked of the factory from now on come from the XML (notes: without this call the
  // default QoS ignore the profile).
  factory->load_profiles();
  g_loaded_profiles = file;
}

// ARGUS_DDS_LOG=warning|info: Fast DDS' own log at that verbosity (default: its errors only).
// For looking into discovery and security handshakes.
void set_fastdds_log_verbosity() {
  const char* env = std::getenv("ARGUS_DDS_LOG");
  if (env == nullptr || *env == '\0') return;
  const std::string v = env;
  using fdds::Log;
  if (v == "warning") {
    Log::SetVerbosity(Log::Warning);
  } else if (v == "info") {
    Log::SetVerbosity(Log::Info);
  } else if (v == "error") {
    Log::SetVerbosity(Log::Error);
  } else {
    throw usage_error("ARGUS_DDS_LOG='" + v + "': expected error, warning or info");
  }
}

// ROS_DISCOVERY_SERVER=IP:PORT[;IP:PORT...] (Fast DDS' own variable, the n-th entry being
// server id n, as `fastdds discovery -i n` expects): the participant becomes a client of those
// servers. Fast DDS applies the variable by itself only to participants on its built-in
// transports, and argus' profiles define their own, so it is applied here. A participant that
// watches discovery (a listener: recorder, launcher, topic tools, the lockstep master) must
// learn of every endpoint, also those it does not match: a SUPER_CLIENT; the others CLIENTs.
void apply_discovery_server(fdds::DomainParticipantQos& qos, bool watches_discovery) {
  namespace frtps = eprosima::fastdds::rtps;
  if (frtps::ros_discovery_server_env().empty()) return;
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  if (discovery.discoveryProtocol != eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE) return;
  frtps::RemoteServerList_t servers;
  if (!frtps::load_environment_server_info(servers) || servers.empty()) {
    throw usage_error("ROS_DISCOVERY_SERVER='" + frtps::ros_discovery_server_env() +
                      "': expected IP:PORT[;IP:PORT...] of Fast DDS discovery servers");
  }
  discovery.discoveryProtocol = watches_discovery ? eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                                  : eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers = servers;
}

}  // namespace

uint32_t resolve_domain(std::optional<uint32_t> flag, uint32_t config_value) {
  uint32_t domain = config_value;
  if (const char* env = std::getenv("ARGUS_DOMAIN"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (end == env || *end != '\0' || v < 0 || v > kMaxDomainId) {
      throw usage_error("ARGUS_DOMAIN='" + std::string(env) + "': expected a domain id in [0, " +
                        std::to_string(kMaxDomainId) + "]");
    }
    domain = static_cast<uint32_t>(v);
  }
  if (flag) domain = *flag;
  if (domain > kMaxDomainId) {
    throw usage_error("domain id " + std::to_string(domain) + " is above " +
                      std::to_string(kMaxDomainId) + " (Fast DDS cannot build its ports)");
  }
  return domain;
}

std::string resolve_profiles_file(const std::string& configured) {
  if (!configured.empty()) return configured;
  if (const char* env = std::getenv("ARGUS_DDS_PROFILES"); env != nullptr && *env != '\0') {
    return env;
  }
  return (fs::path(paths::share_dir()) / "profiles" / "argus_default.xml").string();
}

std::string resolve_participant_profile(const std::string& configured) {
  if (!configured.empty()) return configured;
  if (const char* env = std::getenv("ARGUS_DDS_PARTICIPANT"); env != nullptr && *env != '\0') {
    return env;
  }
  return qos::kParticipant;
}

// ---------------------------------------------------------------------------------------
// MatchGuard: DDS Security's discovered-but-unmatched endpoint pairs (issue 22 §2)

namespace {
namespace rtps = eprosima::fastrtps::rtps;

template <typename T>
std::string to_text(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

template <typename ProxyData>
EndpointInfo remote_info(const ProxyData& d, bool writer) {
  EndpointInfo e;
  e.guid = to_text(d.guid());
  e.participant = to_text(d.guid().guidPrefix);
  e.topic = d.topicName().to_string();
  e.type = d.typeName().to_string();
  e.writer = writer;
  e.reliable = d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.durability = static_cast<int>(d.m_qos.m_durability.kind);
  return e;
}

EndpointInfo local_info(fdds::DataWriter* w) {
  EndpointInfo e;
  e.guid = to_text(w->guid());
  e.participant = to_text(w->guid().guidPrefix);
  e.topic = w->get_topic()->get_name();
  e.type = w->get_topic()->get_type_name();
  e.writer = true;
  const fdds::DataWriterQos qos = w->get_qos();
  e.reliable = qos.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.durability = static_cast<int>(qos.durability().kind);
  return e;
}

EndpointInfo local_info(fdds::DataReader* r) {
  EndpointInfo e;
  e.guid = to_text(r->guid());
  e.participant = to_text(r->guid().guidPrefix);
  e.topic = r->get_topicdescription()->get_name();
  e.type = r->get_topicdescription()->get_type_name();
  e.writer = false;
  const fdds::DataReaderQos qos = r->get_qos();
  e.reliable = qos.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.durability = static_cast<int>(qos.durability().kind);
  return e;
}

constexpr int kMaxRecreations = 3;  // per endpoint: a pair that never matches is not re-made for ever
}  // namespace

// The participant's listener when security is on: records what discovery reports (and passes it
// on to the listener the owner gave), learns the matches of the participant's endpoints, and
// every 200 ms looks for pairs that stay unmatched (MatchWatch).
class MatchGuard : public fdds::DomainParticipantListener {
 public:
  MatchGuard(fdds::DomainParticipantListener* forward, double bound_s, std::string name)
      : forward_(forward),
        watch_(std::chrono::duration_cast<MatchWatch::Clock::duration>(std::chrono::duration<double>(bound_s))),
        name_(std::move(name)) {
    thread_ = std::thread([this] { run(); });
  }
  ~MatchGuard() override {
    {
      std::lock_guard<std::mutex> lock(stop_mutex_);
      stop_ = true;
    }
    stop_cv_.notify_all();
    thread_.join();
  }
  MatchGuard(const MatchGuard&) = delete;
  MatchGuard& operator=(const MatchGuard&) = delete;

  void on_participant_discovery(fdds::DomainParticipant* p, rtps::ParticipantDiscoveryInfo&& info) override {
    using S = rtps::ParticipantDiscoveryInfo;
    if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      std::lock_guard<std::mutex> lock(watch_mutex_);
      watch_.participant_removed(to_text(info.info.m_guid.guidPrefix));
    }
    if (forward_ != nullptr) forward_->on_participant_discovery(p, std::move(info));
  }
  void on_publisher_discovery(fdds::DomainParticipant* p, rtps::WriterDiscoveryInfo&& info) override {
    remote(remote_info(info.info, /*writer=*/true),
           info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ||
               info.status == rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER);
    if (forward_ != nullptr) forward_->on_publisher_discovery(p, std::move(info));
  }
  void on_subscriber_discovery(fdds::DomainParticipant* p, rtps::ReaderDiscoveryInfo&& info) override {
    remote(remote_info(info.info, /*writer=*/false),
           info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER ||
               info.status == rtps::ReaderDiscoveryInfo::CHANGED_QOS_READER);
    if (forward_ != nullptr) forward_->on_subscriber_discovery(p, std::move(info));
  }

  void added(GuardedEndpoint* endpoint, const EndpointInfo& info) {
    {
      std::lock_guard<std::mutex> lock(registry_mutex_);
      endpoints_[info.guid] = endpoint;
    }
    std::lock_guard<std::mutex> lock(watch_mutex_);
    watch_.local_added(info, MatchWatch::Clock::now());
  }
  void removed(GuardedEndpoint* endpoint) {
    std::string guid;
    {
      // Waits for a re-creation of this endpoint in progress (run() holds the registry).
      std::lock_guard<std::mutex> lock(registry_mutex_);
      for (auto it = endpoints_.begin(); it != endpoints_.end(); ++it) {
        if (it->second == endpoint) {
          guid = it->first;
          endpoints_.erase(it);
          break;
        }
      }
    }
    if (guid.empty()) return;
    std::lock_guard<std::mutex> lock(watch_mutex_);
    watch_.local_removed(guid);
  }
  /// During a re-creation, on the guard's thread (which holds the registry already); `info`
  /// of the new DDS endpoint, nullptr when none could be made.
  void replaced(const std::string& old_guid, GuardedEndpoint* endpoint, const EndpointInfo* info) {
    endpoints_.erase(old_guid);
    if (info != nullptr) endpoints_[info->guid] = endpoint;
    std::lock_guard<std::mutex> lock(watch_mutex_);
    watch_.local_removed(old_guid);
    if (info != nullptr) watch_.local_added(*info, MatchWatch::Clock::now());
  }
  void matched(const std::string& local, const std::string& remote, bool is_matched) {
    std::lock_guard<std::mutex> lock(watch_mutex_);
    watch_.on_match(local, remote, is_matched);
  }

  [[nodiscard]] uint64_t faults() const { return faults_.load(); }
  [[nodiscard]] uint64_t recreated() const { return recreated_.load(); }
  [[nodiscard]] size_t unmatched() const {
    std::lock_guard<std::mutex> lock(watch_mutex_);
    return watch_.unmatched();
  }

 private:
  void remote(const EndpointInfo& info, bool present) {
    std::lock_guard<std::mutex> lock(watch_mutex_);
    if (present) watch_.remote_discovered(info, MatchWatch::Clock::now());
    else watch_.remote_removed(info.guid);
  }

  void run() {
    std::unique_lock<std::mutex> stop_lock(stop_mutex_);
    while (!stop_cv_.wait_for(stop_lock, std::chrono::milliseconds(200), [this] { return stop_; })) {
      std::vector<MatchWatch::Pending> late;
      {
        std::lock_guard<std::mutex> lock(watch_mutex_);
        late = watch_.overdue(MatchWatch::Clock::now());
      }
      for (const auto& p : late) {
        faults_.fetch_add(1);
        const char* kind = p.local.writer ? "writer" : "reader";
        std::lock_guard<std::mutex> lock(registry_mutex_);
        const auto it = endpoints_.find(p.local.guid);
        const bool recreated = it != endpoints_.end() && it->second->recreate_if_unused();
        if (recreated) recreated_.fetch_add(1);
        ARGUS_WARN("DDS Security: " << name_ << "'s " << kind << " on '" << p.local.topic << "' (" << p.local.guid
                                    << ") has known the " << (p.remote.writer ? "writer " : "reader ") << p.remote.guid
                                    << " for " << format::fixed(std::chrono::duration<double>(p.waited).count(), 1)
                                    << " s and never matched it (a lost key exchange, or a QoS policy of the "
                                       "peer that argus' profiles do not set): "
                                    << (recreated ? "re-created it"
                                                  : "not re-created (it has carried samples already, or was re-made "
                                                    "too often)"));
      }
    }
  }

  fdds::DomainParticipantListener* forward_;
  mutable std::mutex watch_mutex_;
  MatchWatch watch_;                                      // guarded by watch_mutex_
  std::mutex registry_mutex_;
  std::map<std::string, GuardedEndpoint*> endpoints_;    // guarded by registry_mutex_
  std::string name_;
  std::atomic<uint64_t> faults_{0}, recreated_{0};
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stop_ = false;  // guarded by stop_mutex_
  std::thread thread_;
};

Participant::Participant(const ParticipantOptions& options) : domain_id_(options.domain_id) {
  const std::string profiles = resolve_profiles_file(options.profiles_file);
  set_fastdds_log_verbosity();
  argus_profile_ = profiles != kFastDdsDefaultProfile;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (argus_profile_) {
    load_profiles_once(profiles);
    const std::string participant = resolve_participant_profile(options.participant_profile);
    if (factory->get_participant_qos_from_profile(participant, qos) != ReturnCode_t::RETCODE_OK) {
      throw usage_error("DDS profile file '" + profiles + "' has no participant profile '" + participant +
                        "' (set by dds.participant_profile or ARGUS_DDS_PARTICIPANT)");
    }
  } else {
    qos = factory->get_default_participant_qos();
  }
  qos.name(options.name);
  apply_discovery_server(qos, options.listener != nullptr);
  std::optional<SecurityFiles> security;
  const auto keystore = resolve_keystore(options.security_keystore);
  if (!keystore && (!options.secure_peers.empty() || std::getenv("ARGUS_DDS_PEERS") != nullptr)) {
    ARGUS_WARN("secure peer hosts are named (ARGUS_DDS_PEERS or `peers`) but no DDS Security keystore: they are "
               "not used; without security, discovery across hosts is by multicast or a discovery server");
  }
  if (keystore) {
    security = locate_security_files(*keystore, resolve_identity(options.security_identity, options.name));
    verify_security_files(*security);  // a clear error here instead of a participant that never matches
    apply_security(*security, options.domain_id, resolve_secure_peers(options.secure_peers), qos);
    security_identity_ = security->identity;
    // Two secure participants of one process (the recorder's, the launcher's) would hand each
    // other their handshake messages on the sender's thread, beside the receive thread, into
    // the same unlocked temporaries as single_port_secure_discovery avoids (security.hpp).
    // Builtin traffic through the transport instead; user data stays intra-process.
    auto settings = eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings();
    if (settings.intraprocess_delivery == eprosima::fastrtps::INTRAPROCESS_FULL) {
      settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_USER_DATA_ONLY;
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
    }
  }
  fdds::DomainParticipantListener* listener = options.listener;
  if (security) {
    guard_ = std::make_unique<MatchGuard>(options.listener, options.secure_match_timeout_s, options.name);
    listener = guard_.get();
  }
  participant_ = factory->create_participant(options.domain_id, qos, listener, fdds::StatusMask::none());
  if (participant_ == nullptr) {
    if (security) {
      throw runtime_error("cannot create a secure DDS participant on domain " +
                          std::to_string(options.domain_id) + " as identity '" + security->identity +
                          "' of keystore " + security->keystore +
                          ": the Fast DDS security plugins refused it (their log line above says why)");
    }
    throw runtime_error("cannot create a DDS participant on domain " +
                        std::to_string(options.domain_id));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw runtime_error("cannot create the DDS publisher/subscriber");
  }
  ARGUS_DEBUG("DDS participant '" << options.name << "' on domain " << options.domain_id
                                  << (argus_profile_ ? " with " + profiles : " (Fast DDS defaults)")
                                  << (security ? ", DDS Security as '" + security->identity + "'" : ""));
}

Participant::~Participant() {
  // Writers and readers belong to their owners and are gone by now; topics, publisher and
  // subscriber go with the participant. Deleting it removes its /dev/shm segments and ports.
  participant_->set_listener(nullptr);
  guard_.reset();
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

uint64_t Participant::match_faults() const { return guard_ ? guard_->faults() : 0; }
uint64_t Participant::endpoints_recreated() const { return guard_ ? guard_->recreated() : 0; }
size_t Participant::unmatched_pairs() const { return guard_ ? guard_->unmatched() : 0; }

fdds::Topic* Participant::topic(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string type_name = type.get_type_name();
  if (auto it = types_.find(type_name); it != types_.end()) {
    // One participant registers a type name once, with one serializer. A raw endpoint and a
    // typed one of the same type would share it and overrun each other's samples.
    const fdds::TopicDataType& have = *it->second.get();
    const fdds::TopicDataType& want = *type.get();
    if (typeid(have) != typeid(want)) {
      throw runtime_error("type " + type_name +
                          " is already registered with another type support in this "
                          "participant: use a separate participant for raw endpoints");
    }
  }
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type_name) {
      throw runtime_error("topic '" + name + "' has type " + it->second->get_type_name() +
                          " in this process, not " + type_name);
    }
    return it->second;
  }
  if (types_.find(type_name) == types_.end()) {
    // Other vendors' DDS (Cyclone) refuse endpoints that announce TypeInformation: announce
    // neither it nor the TypeObject (notes, "Other DDS vendors").
    type->auto_fill_type_information(false);
    type->auto_fill_type_object(false);
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw runtime_error("cannot register DDS type " + type_name);
    }
    types_.emplace(type_name, type);
  }
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw runtime_error("cannot create DDS topic '" + name + "'");
  topics_.emplace(name, t);
  return t;
}

fdds::DataWriterQos Participant::writer_qos(const std::string& profile) const {
  fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
  if (argus_profile_ && publisher_->get_datawriter_qos_from_profile(profile, qos) !=
                            ReturnCode_t::RETCODE_OK) {
    throw usage_error("DDS profile has no data_writer profile '" + profile + "'");
  }
  return qos;
}

fdds::DataReaderQos Participant::reader_qos(const std::string& profile) const {
  fdds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
  if (argus_profile_ && subscriber_->get_datareader_qos_from_profile(profile, qos) !=
                            ReturnCode_t::RETCODE_OK) {
    throw usage_error("DDS profile has no data_reader profile '" + profile + "'");
  }
  if (!argus_profile_) {
    // Fast DDS' default reader is best effort; match the reliable default writer so the
    // comparison is of transports, not of reliability.
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  }
  return qos;
}

// ---------------------------------------------------------------------------------------
// WriterBase

WriterBase::WriterBase(Participant& participant, const std::string& topic,
                       fdds::TypeSupport type, const std::string& profile)
    : participant_(participant), topic_name_(topic) {
  fdds::Topic* t = participant_.topic(topic, std::move(type));
  writer_ = participant_.publisher()->create_datawriter(t, participant_.writer_qos(profile),
                                                        &listener_);
  if (writer_ == nullptr) {
    throw runtime_error("cannot create a DDS writer on '" + topic + "' with profile '" + profile +
                        "'");
  }
  guard_added();
}

void WriterBase::guard_added() {
  if (MatchGuard* g = participant_.match_guard()) {
    g->added(this, local_info(writer_));
  }
}

WriterBase::~WriterBase() {
  if (MatchGuard* g = participant_.match_guard()) g->removed(this);
  writer_->set_listener(nullptr);
  participant_.publisher()->delete_datawriter(writer_);
}

fdds::DataWriter* WriterBase::native() const {
  std::lock_guard<std::mutex> lock(native_mutex_);
  return writer_;
}

bool WriterBase::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  std::lock_guard<std::mutex> lock(native_mutex_);
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
             static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000))) ==
         ReturnCode_t::RETCODE_OK;
}

bool WriterBase::recreate_if_unused() {
  std::lock_guard<std::mutex> lock(native_mutex_);
  if (written_.load() > 0 || failed_.load() > 0 || recreations_ >= kMaxRecreations) return false;
  // The new one first (the old one stays if that fails), with the old one's topic and QoS.
  writer_->set_listener(nullptr);
  fdds::DataWriter* fresh =
      participant_.publisher()->create_datawriter(writer_->get_topic(), writer_->get_qos(), &listener_);
  if (fresh == nullptr) {
    writer_->set_listener(&listener_);
    return false;
  }
  const std::string old_guid = to_text(writer_->guid());
  participant_.publisher()->delete_datawriter(writer_);
  writer_ = fresh;
  ++recreations_;
  const EndpointInfo info = local_info(writer_);
  participant_.match_guard()->replaced(old_guid, this, &info);
  return true;
}

bool WriterBase::write_sample(void* sample) {
  std::lock_guard<std::mutex> lock(native_mutex_);
  if (writer_->write(sample)) {
    written_.fetch_add(1);
    return true;
  }
  failed_.fetch_add(1);
  return false;
}

int WriterBase::matched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return matched_;
}

bool WriterBase::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return matched_cv_.wait_for(lock, timeout, [&] { return matched_ >= count; });
}

void WriterBase::Listener::on_publication_matched(fdds::DataWriter* writer,
                                                  const fdds::PublicationMatchedStatus& status) {
  if (MatchGuard* g = owner_->participant_.match_guard(); g != nullptr && status.current_count_change != 0) {
    g->matched(to_text(writer->guid()), to_text(rtps::iHandle2GUID(status.last_subscription_handle)),
               status.current_count_change > 0);
  }
  {
    std::lock_guard<std::mutex> lock(owner_->mutex_);
    owner_->matched_ = status.current_count;
  }
  owner_->matched_cv_.notify_all();
}

// ---------------------------------------------------------------------------------------
// ReaderBase

ReaderBase::ReaderBase(Participant& participant, const std::string& topic,
                       fdds::TypeSupport type, const std::string& profile)
    : participant_(participant), topic_name_(topic), type_(std::move(type)), profile_(profile) {}

fdds::DataReader* ReaderBase::create_native() {
  fdds::Topic* t = participant_.topic(topic_name_, type_);
  return participant_.subscriber()->create_datareader(t, participant_.reader_qos(profile_), &listener_);
}

void ReaderBase::start(DrainFn drain) {
  drain_ = drain;
  {
    std::lock_guard<std::mutex> lock(native_mutex_);
    reader_ = create_native();
  }
  if (reader_ == nullptr) {
    throw runtime_error("cannot create a DDS reader on '" + topic_name_ + "' with profile '" +
                        profile_ + "'");
  }
  guard_added();
}

void ReaderBase::guard_added() {
  if (MatchGuard* g = participant_.match_guard()) {
    g->added(this, local_info(reader_));
  }
}

void ReaderBase::stop() {
  if (MatchGuard* g = participant_.match_guard()) g->removed(this);
  std::lock_guard<std::mutex> lock(native_mutex_);
  if (reader_ == nullptr) return;
  reader_->set_listener(nullptr);
  participant_.subscriber()->delete_datareader(reader_);
  reader_ = nullptr;
}

fdds::DataReader* ReaderBase::native() const {
  std::lock_guard<std::mutex> lock(native_mutex_);
  return reader_;
}

bool ReaderBase::recreate_if_unused() {
  std::lock_guard<std::mutex> lock(native_mutex_);
  if (reader_ == nullptr || received_.load() > 0 || recreations_ >= kMaxRecreations) return false;
  // The old one goes first: two readers of this queue would deliver every sample twice. It has
  // received nothing, so nothing it held is lost.
  const std::string old_guid = to_text(reader_->guid());
  reader_->set_listener(nullptr);
  participant_.subscriber()->delete_datareader(reader_);
  {
    std::lock_guard<std::mutex> match_lock(match_mutex_);
    matched_ = 0;
  }
  reader_ = create_native();
  ++recreations_;
  if (reader_ == nullptr) {
    ARGUS_ERROR("the DDS reader on '" << topic_name_ << "' could not be re-created: it receives nothing now");
    participant_.match_guard()->replaced(old_guid, this, nullptr);
    return false;
  }
  const EndpointInfo info = local_info(reader_);
  participant_.match_guard()->replaced(old_guid, this, &info);
  return true;
}

ReaderBase::~ReaderBase() { stop(); }

int ReaderBase::matched() const {
  std::lock_guard<std::mutex> lock(match_mutex_);
  return matched_;
}

bool ReaderBase::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(match_mutex_);
  return matched_cv_.wait_for(lock, timeout, [&] { return matched_ >= count; });
}

void ReaderBase::Listener::on_subscription_matched(fdds::DataReader* reader,
                                                   const fdds::SubscriptionMatchedStatus& s) {
  if (MatchGuard* g = owner_->participant_.match_guard(); g != nullptr && s.current_count_change != 0) {
    g->matched(to_text(reader->guid()), to_text(rtps::iHandle2GUID(s.last_publication_handle)),
               s.current_count_change > 0);
  }
  {
    std::lock_guard<std::mutex> lock(owner_->match_mutex_);
    owner_->matched_ = s.current_count;
  }
  owner_->matched_cv_.notify_all();
}

void ReaderBase::Listener::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  owner_->lost_.store(static_cast<uint64_t>(s.total_count));
}

namespace {
int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<int64_t>(t.seconds()) * time::kNsPerSec + static_cast<int64_t>(t.nanosec());
}
}  // namespace

void fill_meta(const fdds::SampleInfo& info, SampleMeta* meta) {
  meta->source_timestamp_ns = to_ns(info.source_timestamp);
  meta->reception_timestamp_ns = to_ns(info.reception_timestamp);
  meta->writer_sequence = info.sample_identity.sequence_number().to64long();
  const auto& guid = info.sample_identity.writer_guid();
  for (size_t i = 0; i < 12; ++i) meta->writer_guid[i] = guid.guidPrefix.value[i];
  for (size_t i = 0; i < 4; ++i) meta->writer_guid[12 + i] = guid.entityId.value[i];
}

}  // namespace argus::dds
