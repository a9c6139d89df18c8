#!/usr/bin/env bash
# Creates (or extends) a DDS Security keystore for argus: the builtin PKI-DH authentication,
# Access-Permissions access control and AES-GCM-GMAC encryption of the OMG DDS Security spec
# (Fast DDS' builtin plugins). Services use it when ARGUS_SECURITY_KEYSTORE names it (or
# `argus launch --keystore DIR`, or dds.security_keystore in a service config).
#
#   deploy/security/make_keystore.sh KEYSTORE [options] [IDENTITY ...]
#
# With no IDENTITY: one for every process name in deploy/*/launch.pbtxt, plus "launch" (the
# launcher), "tools" (argus topic/bag tools) and "test" (the integration tests' participant).
#
# Options
#   --domains MIN-MAX     domains the governance and permissions cover (default 0-232)
#   --only-topics LIST    the given identities may publish and subscribe only these topics
#                         (comma-separated DDS topic expressions); default: every topic
#   --days N              validity of the CA, certificates and permissions (default 3650)
#   --force               remake identities that exist already
#
# Layout (the service's identity is ARGUS_SECURITY_IDENTITY, set by the launcher to the
# process name, else the participant name):
#   KEYSTORE/public/ca.cert.pem          the CA: signs identities, governance and permissions
#   KEYSTORE/public/governance.xml|p7s   one domain rule: authenticated participants only,
#                                        discovery, liveliness, RTPS messages and every
#                                        topic's data encrypted (AES-GCM), access control on
#   KEYSTORE/private/ca.key.pem          the CA's key: keep it off deployed machines
#   KEYSTORE/identities/NAME/{cert.pem,key.pem,permissions.xml,permissions.p7s}
#
# A second run with new names adds identities signed by the same CA.
set -euo pipefail

usage() { sed -n '2,26p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

keystore="${1:-}"
[ -n "$keystore" ] && [ "${keystore#-}" = "$keystore" ] || usage
shift
domains="0-232"
only_topics=""
days=3650
force=0
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --domains) domains="${2:?--domains needs MIN-MAX}"; shift 2 ;;
    --only-topics) only_topics="${2:?--only-topics needs a list}"; shift 2 ;;
    --days) days="${2:?--days needs a number}"; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) usage ;;
    -*) echo "make_keystore: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
command -v openssl > /dev/null || { echo "make_keystore: openssl not found (apt-get install openssl)" >&2; exit 1; }
if ! [[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || [ "${BASH_REMATCH[1]}" -gt "${BASH_REMATCH[2]}" ] \
   || [ "${BASH_REMATCH[2]}" -gt 232 ]; then
  echo "make_keystore: --domains '$domains': expected MIN-MAX with MIN <= MAX <= 232" >&2
  exit 2
fi
dmin="${BASH_REMATCH[1]}"
dmax="${BASH_REMATCH[2]}"

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ ${#names[@]} -eq 0 ]; then
  # Every process of every scenario, and the launcher, the tools and the tests.
  mapfile -t names < <( { grep -h -A2 '^process {' "$here"/../*/launch.pbtxt \
                            | sed -n 's/^ *name: *"\([^"]*\)".*/\1/p'; printf '%s\n' launch tools test; } \
                          | sort -u)
fi
for n in "${names[@]}"; do
  [[ "$n" =~ ^[A-Za-z0-9_.-]+$ ]] || { echo "make_keystore: identity '$n': use letters, digits, _ . -" >&2; exit 2; }
done

mkdir -p "$keystore/public" "$keystore/private" "$keystore/identities"
chmod 700 "$keystore/private"
ks="$(cd "$keystore" && pwd)"
ca_key="$ks/private/ca.key.pem"
ca_cert="$ks/public/ca.cert.pem"
quiet() { "$@" > /dev/null 2>&1 || { echo "make_keystore: failed: $*" >&2; "$@"; exit 1; }; }

# Times of the permissions' validity, in the format of the spec (UTC).
not_before="$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')"
not_after="$(date -u +%Y-%m-%dT%H:%M:%S -d "+$days days")"

if [ ! -f "$ca_cert" ]; then
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$ca_key"
  quiet openssl req -x509 -new -key "$ca_key" -sha256 -days "$days" -subj "/O=argus/CN=argus keystore CA" \
    -out "$ca_cert"
  chmod 600 "$ca_key"
  echo "make_keystore: CA created ($ca_cert)"
fi
[ -f "$ca_key" ] || { echo "make_keystore: $ca_key missing: the CA's key is needed to add identities" >&2; exit 1; }

sign() {  # sign IN.xml OUT.p7s: S/MIME with the CA (what Access-Permissions verifies)
  quiet openssl smime -sign -text -in "$1" -out "$2" -signer "$ca_cert" -inkey "$ca_key"
}

if [ ! -f "$ks/public/governance.p7s" ] || [ "$force" = 1 ]; then
  cat > "$ks/public/governance.xml" << EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- argus governance (made by deploy/security/make_keystore.sh): only authenticated
     participants join; discovery, liveliness, whole RTPS messages and every topic's data
     and metadata are encrypted; every read and write is checked against the permissions. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign "$ks/public/governance.xml" "$ks/public/governance.p7s"
fi

topics_xml() {
  if [ -z "$only_topics" ]; then
    echo "<topic>*</topic>"
  else
    local IFS=','
    for t in $only_topics; do echo "<topic>$t</topic>"; done
  fi
}

made=0
for n in "${names[@]}"; do
  dir="$ks/identities/$n"
  if [ -f "$dir/permissions.p7s" ] && [ "$force" = 0 ]; then continue; fi
  mkdir -p "$dir"
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  chmod 600 "$dir/key.pem"
  quiet openssl req -new -key "$dir/key.pem" -subj "/O=argus/CN=$n" -out "$dir/req.pem"
  quiet openssl x509 -req -in "$dir/req.pem" -CA "$ca_cert" -CAkey "$ca_key" -CAcreateserial \
    -CAserial "$ks/private/ca.srl" -sha256 -days "$days" -out "$dir/cert.pem"
  rm -f "$dir/req.pem"
  subject="$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  topics="$(topics_xml)"
  cat > "$dir/permissions.xml" << EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of identity '$n' (made by deploy/security/make_keystore.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <permissions>
    <grant name="$n">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
        <publish><topics>$topics</topics></publish>
        <subscribe><topics>$topics</topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  made=$((made + 1))
done
echo "make_keystore: $ks: $made identities made, $(ls "$ks/identities" | wc -l) in the keystore"
