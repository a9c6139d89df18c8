#pragma once
// DDS Security for argus participants (issue 11): the builtin PKI-DH authentication,
// Access-Permissions access control and AES-GCM-GMAC cryptography of Fast DDS, configured from
// a keystore made by deploy/security/make_keystore.sh (layout there, modelled on SROS2's).
//
// Security is on when a keystore is named: dds.security_keystore in the service config, else
// ARGUS_SECURITY_KEYSTORE (the launcher sets it for its children with --keystore). The identity
// is ParticipantOptions::security_identity, else ARGUS_SECURITY_IDENTITY (the launcher sets the
// process name), else the participant name. Every file is checked before Fast DDS sees it, so a
// missing, foreign or tampered file stops start-up with an error naming it, not with a
// participant that silently never matches.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace argus::dds {

/// The script that makes and extends keystores (named in every error that a keystore causes).
inline constexpr const char* kMakeKeystoreScript = "deploy/security/make_keystore.sh";

/// The folder of `identity` in `keystore` (its certificate, key and permissions).
[[nodiscard]] std::string identity_dir(const std::string& keystore, const std::string& identity);

struct SecurityFiles {
  std::string keystore;
  std::string identity;
  std::string ca_cert;        // public/ca.cert.pem: identity CA and permissions CA
  std::string governance;     // public/governance.p7s
  std::string cert;           // identities/<identity>/cert.pem
  std::string key;            // identities/<identity>/key.pem
  std::string permissions;    // identities/<identity>/permissions.p7s
};

/// The keystore to use: `configured` if not empty, else ARGUS_SECURITY_KEYSTORE; nullopt when
/// neither names one (security off).
[[nodiscard]] std::optional<std::string> resolve_keystore(const std::string& configured);

/// The identity: `explicit_identity` if not empty, else ARGUS_SECURITY_IDENTITY, else
/// `participant_name`.
[[nodiscard]] std::string resolve_identity(const std::string& explicit_identity,
                                           const std::string& participant_name);

/// The files of `identity` in `keystore`. Throws a usage error naming the first missing file
/// and how to make it.
[[nodiscard]] SecurityFiles locate_security_files(const std::string& keystore,
                                                  const std::string& identity);

/// Checks what Fast DDS would refuse, with argus errors (usage): the CA and the identity
/// certificate parse, the certificate is signed by the CA and valid now, the key is the
/// certificate's, governance and permissions carry S/MIME signatures of the CA over unchanged
/// content, and the permissions name the certificate's subject.
void verify_security_files(const SecurityFiles& files);

/// The other hosts a secure participant announces itself to: `configured` if not empty, else
/// ARGUS_DDS_PEERS (IPv4 addresses or host names, separated by commas or spaces; the launcher
/// sets it from the manifest's `peers`). Names are resolved to IPv4 addresses here. Throws a
/// usage error naming the entry that is neither (and where it came from).
[[nodiscard]] std::vector<std::string> resolve_secure_peers(const std::vector<std::string>& configured);

/// Adds the plugin properties for `files` to a participant QoS, and gives a participant with
/// simple discovery one metatraffic port (see single_port_secure_discovery).
void apply_security(const SecurityFiles& files, uint32_t domain_id, const std::vector<std::string>& peer_hosts,
                    eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Participant ids, on this host and on each peer host, that a secure participant announces
/// itself to (initial peers).
inline constexpr int kSecurePeerIds = 32;

/// Fast DDS 2.9.1 matches the handshake endpoints of a newly discovered participant through
/// temporaries that SecurityManager shares without a lock (match_builtin_endpoints; fixed
/// upstream by replacing them with pools, Fast DDS PR #3362, not in Debian's 2.9.1). Discovery
/// reaches a participant on one receive thread per metatraffic port (UDP and shared-memory,
/// multicast and unicast), so two participants discovered at once can get crossed handshake
/// endpoints: that pair never authenticates and stays deaf for the whole run. With one
/// metatraffic port there is one receive thread: a single UDP unicast locator (any address of
/// the transport, port chosen by Fast DDS as usual), no multicast, and the discovery ports of
/// participant ids 0..kSecurePeerIds-1 on 127.0.0.1 and on every host of `peer_hosts` (IPv4
/// addresses) as initial peers: secure participants find those of this host and of the hosts
/// named, nothing else (no multicast). Only when the profile sets no metatraffic locators and no
/// initial peers of its own, and discovery is SIMPLE (a discovery server has its own locators;
/// Fast DDS 2.9's server and client discovery never start the security handshake at all).
/// The other way in, a sibling participant of the same process handing over its handshake
/// messages on its own thread, is closed by Participant (intra-process delivery of user data
/// only, when security is on).
void single_port_secure_discovery(uint32_t domain_id, const std::vector<std::string>& peer_hosts,
                                  eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace argus::dds
