// single_port_secure_discovery (common/dds/security.hpp): a secure participant gets one
// metatraffic port, so that Fast DDS 2.9.1 handles all its discovery and handshakes on one
// receive thread, and finds the participants of this host through unicast initial peers.

#include <gtest/gtest.h>

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <fastrtps/utils/IPLocator.h>

#include <cstdlib>
#include <map>
#include <set>

#include "common/core/error.hpp"
#include "common/dds/security.hpp"

namespace argus::dds {
namespace {

namespace frtps = eprosima::fastrtps::rtps;
using eprosima::fastdds::dds::DomainParticipantQos;

frtps::Locator_t udp(frtps::octet a, frtps::octet b, frtps::octet c, frtps::octet d, uint32_t port = 0) {
  frtps::Locator_t l;
  frtps::IPLocator::setIPv4(l, a, b, c, d);
  l.port = port;
  return l;
}

TEST(SecureDiscovery, OneUnicastMetatrafficLocatorNoMulticastAndThisHostsPortsAsPeers) {
  DomainParticipantQos qos;
  single_port_secure_discovery(7, {}, qos);
  const auto& b = qos.wire_protocol().builtin;
  ASSERT_EQ(b.metatrafficUnicastLocatorList.size(), 1u);
  const frtps::Locator_t& meta = *b.metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(meta.kind, LOCATOR_KIND_UDPv4);
  EXPECT_TRUE(frtps::IPLocator::isAny(meta)) << "any address: the transport's own interfaces";
  EXPECT_EQ(meta.port, 0u) << "Fast DDS picks the participant's port, as without security";
  EXPECT_TRUE(b.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(b.initialPeersList.size(), static_cast<size_t>(kSecurePeerIds));
  int id = 0;
  for (const frtps::Locator_t& peer : b.initialPeersList) {
    EXPECT_EQ(frtps::IPLocator::toIPv4string(peer), "127.0.0.1");
    // RTPS 2.2 9.6.1.1 with the default gains: 7400 + 250 * domain + 10 + 2 * participant id.
    EXPECT_EQ(peer.port, 7400u + 250u * 7u + 10u + 2u * static_cast<uint32_t>(id)) << "participant id " << id;
    ++id;
  }
}

TEST(SecureDiscovery, LeavesAProfilesOwnLocatorsAndPeersAlone) {
  DomainParticipantQos qos;
  qos.wire_protocol().builtin.initialPeersList.push_back(udp(10, 0, 0, 2));
  single_port_secure_discovery(7, {}, qos);
  EXPECT_EQ(qos.wire_protocol().builtin.initialPeersList.size(), 1u);
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficUnicastLocatorList.empty());

  DomainParticipantQos meta;
  meta.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(udp(0, 0, 0, 0, 12000));
  single_port_secure_discovery(7, {}, meta);
  EXPECT_EQ(meta.wire_protocol().builtin.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_TRUE(meta.wire_protocol().builtin.initialPeersList.empty());
}

TEST(SecureDiscovery, LeavesDiscoveryServerClientsAlone) {
  for (const auto protocol : {frtps::DiscoveryProtocol_t::CLIENT, frtps::DiscoveryProtocol_t::SUPER_CLIENT}) {
    DomainParticipantQos qos;
    qos.wire_protocol().builtin.discovery_config.discoveryProtocol = protocol;
    single_port_secure_discovery(7, {}, qos);
    EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficUnicastLocatorList.empty());
    EXPECT_TRUE(qos.wire_protocol().builtin.initialPeersList.empty());
  }
}

TEST(SecureDiscovery, LeavesAProfilesOwnMulticastLocatorAlone) {
  DomainParticipantQos qos;
  qos.wire_protocol().builtin.metatrafficMulticastLocatorList.push_back(udp(239, 255, 0, 1));
  single_port_secure_discovery(7, {}, qos);
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficUnicastLocatorList.empty());
  EXPECT_TRUE(qos.wire_protocol().builtin.initialPeersList.empty());
}

// Secure across hosts: the same participant ids on every host named, after this host's.
TEST(SecureDiscovery, NamedPeerHostsGetTheSamePortsAsThisHost) {
  DomainParticipantQos qos;
  single_port_secure_discovery(7, {"10.0.0.2", "10.0.0.3"}, qos);
  const auto& peers = qos.wire_protocol().builtin.initialPeersList;
  ASSERT_EQ(peers.size(), 3u * static_cast<size_t>(kSecurePeerIds));
  std::map<std::string, std::set<uint32_t>> ports;
  for (const frtps::Locator_t& peer : peers) ports[frtps::IPLocator::toIPv4string(peer)].insert(peer.port);
  ASSERT_EQ(ports.size(), 3u);
  EXPECT_EQ(ports["10.0.0.2"], ports["127.0.0.1"]);
  EXPECT_EQ(ports["10.0.0.3"], ports["127.0.0.1"]);
  EXPECT_EQ(*ports["10.0.0.2"].begin(), 7400u + 250u * 7u + 10u);
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
}

TEST(SecureDiscovery, PeersComeFromTheOptionElseArgusDdsPeersAndABadOneIsNamed) {
  ::setenv("ARGUS_DDS_PEERS", "10.0.0.2, 10.0.0.3,localhost", 1);
  EXPECT_EQ(resolve_secure_peers({}), (std::vector<std::string>{"10.0.0.2", "10.0.0.3", "127.0.0.1"}));
  EXPECT_EQ(resolve_secure_peers({"192.168.7.9"}), (std::vector<std::string>{"192.168.7.9"}));
  ::setenv("ARGUS_DDS_PEERS", "10.0.0.2,10.0.0.300", 1);
  try {
    (void)resolve_secure_peers({});
    ADD_FAILURE() << "no error for an unresolvable peer";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'10.0.0.300' in ARGUS_DDS_PEERS is not an IPv4 address"), std::string::npos)
        << e.what();
  }
  ::unsetenv("ARGUS_DDS_PEERS");
  EXPECT_TRUE(resolve_secure_peers({}).empty());
}

// What the participant calls: the plugins and the one-port layout come together.
TEST(SecureDiscovery, ApplySecuritySetsThePluginsAndTheOnePortLayout) {
  const SecurityFiles f{"ks", "camera", "ks/ca.pem", "ks/gov.p7s", "ks/cert.pem", "ks/key.pem", "ks/perm.p7s"};
  DomainParticipantQos qos;
  apply_security(f, 3, {}, qos);
  const std::string* auth =
      eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(qos.properties(), "dds.sec.auth.plugin");
  ASSERT_NE(auth, nullptr);
  EXPECT_EQ(*auth, "builtin.PKI-DH");
  EXPECT_EQ(qos.wire_protocol().builtin.metatrafficUnicastLocatorList.size(), 1u);
  ASSERT_EQ(qos.wire_protocol().builtin.initialPeersList.size(), static_cast<size_t>(kSecurePeerIds));
  EXPECT_EQ(qos.wire_protocol().builtin.initialPeersList.begin()->port, 7400u + 250u * 3u + 10u);
}

}  // namespace
}  // namespace argus::dds
