#include "common/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <typeinfo>

#include "common/core/error.hpp"
#include "common/core/install_paths.hpp"
#include "common/core/log.hpp"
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
  if (const auto keystore = resolve_keystore(options.security_keystore)) {
    security = locate_security_files(*keystore, resolve_identity(options.security_identity, options.name));
    verify_security_files(*security);  // a clear error here instead of a participant that never matches
    apply_security(*security, options.domain_id, qos);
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
  participant_ = factory->create_participant(options.domain_id, qos, options.listener,
                                             fdds::StatusMask::none());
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
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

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
}

WriterBase::~WriterBase() {
  writer_->set_listener(nullptr);
  participant_.publisher()->delete_datawriter(writer_);
}

bool WriterBase::write_sample(void* sample) {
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

void WriterBase::Listener::on_publication_matched(fdds::DataWriter*,
                                                  const fdds::PublicationMatchedStatus& status) {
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

void ReaderBase::start(DrainFn drain) {
  drain_ = drain;
  fdds::Topic* t = participant_.topic(topic_name_, type_);
  reader_ = participant_.subscriber()->create_datareader(t, participant_.reader_qos(profile_),
                                                         &listener_);
  if (reader_ == nullptr) {
    throw runtime_error("cannot create a DDS reader on '" + topic_name_ + "' with profile '" +
                        profile_ + "'");
  }
}

void ReaderBase::stop() {
  if (reader_ == nullptr) return;
  reader_->set_listener(nullptr);
  participant_.subscriber()->delete_datareader(reader_);
  reader_ = nullptr;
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

void ReaderBase::Listener::on_subscription_matched(fdds::DataReader*,
                                                   const fdds::SubscriptionMatchedStatus& s) {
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
