#include "common/dds/security.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>

#include "common/core/error.hpp"
#include "common/core/log.hpp"

namespace argus::dds {
namespace fs = std::filesystem;

namespace {

template <typename T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

// The newest OpenSSL error as text (and the queue emptied), for messages.
std::string openssl_reason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

Bio open_file(const std::string& path) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  if (!b) throw usage_error("security: cannot read " + path + " (" + openssl_reason() + ")");
  return b;
}

X509Ptr read_cert(const std::string& path, const std::string& what) {
  auto b = open_file(path);
  X509Ptr c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) throw usage_error("security: " + what + " " + path + " is not a PEM certificate (" + openssl_reason() + ")");
  return c;
}

std::string subject_rfc2253(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

// The content of an S/MIME document signed by `ca` (as `openssl smime -sign -text` makes it);
// throws naming `path` when the signature does not verify.
std::string verified_content(const std::string& path, X509* ca, const std::string& what) {
  auto in = open_file(path);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) {
    throw usage_error("security: " + what + " " + path + " is not an S/MIME signed document (" +
                      openssl_reason() + "); make it with " + kMakeKeystoreScript);
  }
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    throw usage_error("security: the signature of " + what + " " + path +
                      " does not verify against the keystore's CA (the file was changed after "
                      "signing, or another CA signed it: " + openssl_reason() +
                      "); sign it again with " + kMakeKeystoreScript);
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

// Text between <tag> and </tag>, trimmed; "" if absent.
std::string element(const std::string& xml, const std::string& tag) {
  const auto b = xml.find("<" + tag + ">");
  if (b == std::string::npos) return {};
  const auto start = b + tag.size() + 2;
  const auto e = xml.find("</" + tag + ">", start);
  if (e == std::string::npos) return {};
  std::string v = xml.substr(start, e - start);
  const auto first = v.find_first_not_of(" \t\r\n");
  const auto last = v.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : v.substr(first, last - first + 1);
}

// "YYYY-MM-DDTHH:MM:SS" (UTC) as seconds since the epoch; nullopt if malformed.
std::optional<time_t> parse_utc(const std::string& s) {
  std::tm tm{};
  if (strptime(s.c_str(), "%Y-%m-%dT%H:%M:%S", &tm) == nullptr) return std::nullopt;
  return timegm(&tm);
}

// Fast DDS wants "file://" + an absolute path (PKIDH.cpp refuses "file:/...").
std::string file_uri(const std::string& path) { return "file://" + path; }

}  // namespace

std::string identity_dir(const std::string& keystore, const std::string& identity) {
  return (fs::path(keystore) / "identities" / identity).string();
}

std::optional<std::string> resolve_keystore(const std::string& configured) {
  if (!configured.empty()) return configured;
  if (const char* env = std::getenv("ARGUS_SECURITY_KEYSTORE"); env != nullptr && *env != '\0') {
    return std::string(env);
  }
  return std::nullopt;
}

std::string resolve_identity(const std::string& explicit_identity, const std::string& participant_name) {
  if (!explicit_identity.empty()) return explicit_identity;
  if (const char* env = std::getenv("ARGUS_SECURITY_IDENTITY"); env != nullptr && *env != '\0') {
    return std::string(env);
  }
  return participant_name;
}

SecurityFiles locate_security_files(const std::string& keystore, const std::string& identity) {
  if (!fs::is_directory(keystore)) {
    throw usage_error("security: keystore '" + keystore + "' is not a folder: make one with " +
                      kMakeKeystoreScript + " " + keystore);
  }
  const fs::path ks = fs::absolute(keystore);
  const fs::path id = identity_dir(ks.string(), identity);
  SecurityFiles f;
  f.keystore = ks.string();
  f.identity = identity;
  f.ca_cert = (ks / "public" / "ca.cert.pem").string();
  f.governance = (ks / "public" / "governance.p7s").string();
  f.cert = (id / "cert.pem").string();
  f.key = (id / "key.pem").string();
  f.permissions = (id / "permissions.p7s").string();
  for (const auto* p : {&f.ca_cert, &f.governance}) {
    if (!fs::exists(*p)) {
      throw usage_error("security: " + *p + " missing: the keystore is incomplete; make it with " +
                        kMakeKeystoreScript + " " + keystore);
    }
  }
  if (!fs::is_directory(id)) {
    throw usage_error("security: keystore '" + keystore + "' has no identity '" + identity +
                      "': add it with " + kMakeKeystoreScript + " " + keystore + " " + identity);
  }
  for (const auto* p : {&f.cert, &f.key, &f.permissions}) {
    if (!fs::exists(*p)) {
      throw usage_error("security: " + *p + " missing: remake the identity with " + kMakeKeystoreScript +
                        " " + keystore + " --force " + identity);
    }
  }
  return f;
}

void verify_security_files(const SecurityFiles& f) {
  ERR_clear_error();
  const auto ca = read_cert(f.ca_cert, "CA certificate");
  const auto cert = read_cert(f.cert, "identity certificate");

  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    throw usage_error("security: identity certificate " + f.cert + " of '" + f.identity +
                      "' does not verify against the keystore's CA " + f.ca_cert + " (" +
                      X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) +
                      "): it belongs to another keystore or has expired");
  }

  {
    auto b = open_file(f.key);
    Key key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!key) throw usage_error("security: private key " + f.key + " is not a PEM key (" + openssl_reason() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      throw usage_error("security: private key " + f.key + " is not the key of certificate " + f.cert);
    }
  }

  const std::string governance = verified_content(f.governance, ca.get(), "governance");
  if (governance.find("<domain_access_rules>") == std::string::npos) {
    throw usage_error("security: governance " + f.governance + " has no <domain_access_rules>");
  }

  const std::string permissions = verified_content(f.permissions, ca.get(), "permissions");
  const std::string subject = element(permissions, "subject_name");
  const std::string have = subject_rfc2253(cert.get());
  if (subject != have) {
    throw usage_error("security: permissions " + f.permissions + " are granted to '" + subject +
                      "', not to the certificate's subject '" + have + "'");
  }
  const auto not_after = parse_utc(element(permissions, "not_after"));
  if (!not_after) throw usage_error("security: permissions " + f.permissions + " have no valid <not_after>");
  if (*not_after < std::time(nullptr)) {
    throw usage_error("security: permissions " + f.permissions + " expired at " +
                      element(permissions, "not_after") + " UTC: make new ones with " + kMakeKeystoreScript);
  }
}

std::vector<std::string> resolve_secure_peers(const std::vector<std::string>& configured) {
  std::vector<std::string> entries = configured;
  std::string origin = "the secure peers";
  if (entries.empty()) {
    const char* env = std::getenv("ARGUS_DDS_PEERS");
    if (env == nullptr) return {};
    origin = "ARGUS_DDS_PEERS";
    std::string word;
    for (const char c : std::string(env) + ",") {
      if (c == ',' || c == ' ' || c == '\t') {
        if (!word.empty()) entries.push_back(word);
        word.clear();
      } else {
        word += c;
      }
    }
  }
  std::vector<std::string> out;
  for (const std::string& e : entries) {
    in_addr numeric{};
    if (::inet_pton(AF_INET, e.c_str(), &numeric) == 1) {
      out.push_back(e);
      continue;
    }
    if (e.find_first_not_of("0123456789.") == std::string::npos) {
      throw usage_error("security: '" + e + "' in " + origin + " is not an IPv4 address");
    }
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    if (::getaddrinfo(e.c_str(), nullptr, &hints, &found) != 0 || found == nullptr) {
      throw usage_error("security: '" + e + "' in " + origin +
                        " is neither an IPv4 address nor a host name this host can resolve");
    }
    char text[INET_ADDRSTRLEN] = {};
    ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
    ::freeaddrinfo(found);
    out.emplace_back(text);
  }
  return out;
}

void single_port_secure_discovery(uint32_t domain_id, const std::vector<std::string>& peer_hosts,
                                  eprosima::fastdds::dds::DomainParticipantQos& qos) {
  namespace frtps = eprosima::fastrtps::rtps;
  auto& builtin = qos.wire_protocol().builtin;
  const auto peers_unused = [&](const char* why) {
    if (!peer_hosts.empty()) ARGUS_WARN("DDS Security: the peer hosts (ARGUS_DDS_PEERS or `peers`) are not used: " << why);
  };
  if (builtin.discovery_config.discoveryProtocol != frtps::DiscoveryProtocol_t::SIMPLE) {
    peers_unused("discovery goes through a discovery server");
    return;
  }
  if (!builtin.metatrafficUnicastLocatorList.empty() || !builtin.metatrafficMulticastLocatorList.empty() ||
      !builtin.initialPeersList.empty()) {
    peers_unused("the DDS profile sets metatraffic locators or initial peers of its own");
    return;
  }
  frtps::Locator_t unicast;  // UDPv4, any address (the transport's interfaces), port 0: Fast DDS picks it
  builtin.metatrafficUnicastLocatorList.push_back(unicast);
  std::vector<std::string> hosts{"127.0.0.1"};
  hosts.insert(hosts.end(), peer_hosts.begin(), peer_hosts.end());
  for (const std::string& host : hosts) {
    for (uint32_t id = 0; id < static_cast<uint32_t>(kSecurePeerIds); ++id) {
      frtps::Locator_t peer;
      frtps::IPLocator::setIPv4(peer, host);
      peer.port = qos.wire_protocol().port.getUnicastPort(domain_id, id);  // RTPS 2.2 §9.6.1.1
      builtin.initialPeersList.push_back(peer);
    }
  }
  // A transport on other interfaces than loopback (the LAN profile) and no peer hosts named:
  // peers on other hosts are not among the initial peers, and nothing else would say so.
  if (!peer_hosts.empty()) return;
  for (const auto& t : qos.transport().user_transports) {
    const auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t);
    if (udp && udp->interfaceWhiteList != std::vector<std::string>{"127.0.0.1"}) {
      ARGUS_WARN("DDS Security: this participant discovers secure peers on this host only (one metatraffic "
                 "port against a Fast DDS 2.9 race, see common/dds/security.hpp); across hosts name the other "
                 "hosts in ARGUS_DDS_PEERS or the manifest's `peers`");
      break;
    }
  }
}

void apply_security(const SecurityFiles& f, uint32_t domain_id, const std::vector<std::string>& peer_hosts,
                    eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& p = qos.properties().properties();
  const auto add = [&p](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(f.ca_cert));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(f.cert));
  add("dds.sec.auth.builtin.PKI-DH.private_key", file_uri(f.key));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(f.ca_cert));
  add("dds.sec.access.builtin.Access-Permissions.governance", file_uri(f.governance));
  add("dds.sec.access.builtin.Access-Permissions.permissions", file_uri(f.permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  single_port_secure_discovery(domain_id, peer_hosts, qos);
}

}  // namespace argus::dds
