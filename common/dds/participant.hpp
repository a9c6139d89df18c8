#pragma once
// One DDS participant per process, RAII. Writers and readers are created through it and must
// not outlive it. The participant loads the argus XML profile before asking for any QoS
// (Fast DDS ignores XML profiles for default QoS unless they were loaded first).

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace argus::dds {

namespace fdds = eprosima::fastdds::dds;

/// Value of ParticipantOptions::profiles_file that skips the argus profile (comparisons only).
inline constexpr const char* kFastDdsDefaultProfile = "fastdds-default";

struct ParticipantOptions {
  uint32_t domain_id = 0;
  /// XML profile file; empty = ARGUS_DDS_PROFILES, else <exe>/../share/argus/profiles/
  /// argus_default.xml. kFastDdsDefaultProfile = Fast DDS' built-in defaults.
  std::string profiles_file;
  /// Participant name seen in discovery (the service instance name).
  std::string name = "argus";
  /// Participant profile of the XML; empty = ARGUS_DDS_PARTICIPANT, else qos::kParticipant
  /// (loopback UDP + shared memory). qos::kParticipantUdp: loopback UDP only.
  std::string participant_profile;
  /// Discovery callbacks (e.g. a DiscoveryMonitor), installed at creation with
  /// StatusMask::none() so that readers keep their data callbacks. Must outlive the participant.
  fdds::DomainParticipantListener* listener = nullptr;
  /// DDS Security keystore (common/dds/security.hpp); empty = ARGUS_SECURITY_KEYSTORE, and
  /// security is off when neither names one.
  std::string security_keystore;
  /// Identity in the keystore; empty = ARGUS_SECURITY_IDENTITY, else `name`.
  std::string security_identity;
  /// Other hosts a secure participant announces itself to (addresses or names); empty =
  /// ARGUS_DDS_PEERS (common/dds/security.hpp, resolve_secure_peers).
  std::vector<std::string> secure_peers;
  /// DDS Security: a local endpoint that has discovered a compatible peer and not matched it
  /// after this long is a fault (Fast DDS 2.9.1 can lose a pair's key material), logged with
  /// both GUIDs, counted, and the endpoint re-created when it has carried no sample yet [s].
  double secure_match_timeout_s = 5.0;
};

/// What a participant's match guard can ask of one of its endpoints (WriterBase, ReaderBase).
class GuardedEndpoint {
 public:
  virtual ~GuardedEndpoint() = default;
  /// Deletes and re-creates the DDS endpoint with the same QoS, if it has carried no sample yet
  /// (nothing can be lost then). False when it has, or when re-creating failed.
  virtual bool recreate_if_unused() = 0;
};

class MatchGuard;  // participant.cpp: DDS Security's discovered-but-unmatched pairs

/// Domain id by precedence: the flag, then ARGUS_DOMAIN, then the config value. Throws a
/// usage error for an ARGUS_DOMAIN that is not a number in [0, 232].
[[nodiscard]] uint32_t resolve_domain(std::optional<uint32_t> flag, uint32_t config_value);

/// The profile file resolve would load for `configured` (see ParticipantOptions).
[[nodiscard]] std::string resolve_profiles_file(const std::string& configured);

/// The participant profile for `configured` (see ParticipantOptions::participant_profile).
[[nodiscard]] std::string resolve_participant_profile(const std::string& configured);

class Participant {
 public:
  /// Throws argus::Error (runtime) when the participant cannot be created, (usage) when the
  /// profile file is missing or invalid.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] fdds::DomainParticipant* native() const { return participant_; }
  [[nodiscard]] uint32_t domain_id() const { return domain_id_; }
  [[nodiscard]] bool uses_argus_profile() const { return argus_profile_; }
  /// The keystore identity this participant authenticated with; empty when security is off.
  [[nodiscard]] const std::string& security_identity() const { return security_identity_; }

  /// The topic `name` of type `type` (registered on first use with TypeInformation and
  /// TypeObject auto-fill off, so that other vendors' DDS can match). Throws on a type clash.
  fdds::Topic* topic(const std::string& name, fdds::TypeSupport type);

  /// QoS of a named profile in the XML; with the Fast DDS default profile, its defaults.
  [[nodiscard]] fdds::DataWriterQos writer_qos(const std::string& profile) const;
  [[nodiscard]] fdds::DataReaderQos reader_qos(const std::string& profile) const;

  [[nodiscard]] fdds::Publisher* publisher() const { return publisher_; }
  [[nodiscard]] fdds::Subscriber* subscriber() const { return subscriber_; }

  /// DDS Security only (0 otherwise): pairs of this participant's endpoints with a discovered,
  /// compatible peer that were not matched within secure_match_timeout_s, and the endpoints
  /// re-created for it.
  [[nodiscard]] uint64_t match_faults() const;
  [[nodiscard]] uint64_t endpoints_recreated() const;
  /// Compatible pairs of this participant's endpoints and discovered peers not matched now
  /// (0 without security): a lockstep master starts only when there are none.
  [[nodiscard]] size_t unmatched_pairs() const;
  /// The match guard of a secure participant (nullptr otherwise), for its endpoints.
  [[nodiscard]] MatchGuard* match_guard() const { return guard_.get(); }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  uint32_t domain_id_ = 0;
  bool argus_profile_ = true;
  std::string security_identity_;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;      // guarded by mutex_
  std::map<std::string, fdds::TypeSupport> types_;  // guarded by mutex_
  std::unique_ptr<MatchGuard> guard_;               // with DDS Security only
};

}  // namespace argus::dds
