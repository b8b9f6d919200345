#!/usr/bin/env bash
# make-pki.sh DIR [--days N] [--domains MIN-MAX]
#
# Makes the DDS-Security files of a granflow plant (docs/deploy.md, docs/dds.md)
# with Debian's openssl:
#
#   DIR/ca/identity_ca.{pem,key}      identity CA: signs the participants' certificates
#   DIR/ca/permissions_ca.{pem,key}   permissions CA: signs governance and permissions
#   DIR/governance.xml, .p7s          the domain rules (S/MIME signed: .p7s): discovery,
#                                     liveliness, RTPS messages and data ENCRYPTed, no
#                                     unauthenticated participants, join access control
#   DIR/<role>/cert.pem, key.pem      a role's identity (ECDSA P-256, signed by the identity CA)
#   DIR/<role>/permissions.xml, .p7s  what the role may publish and subscribe (signed)
#   DIR/<role>.toml                   the --dds-config of the role ([dds] and [dds.security])
#
# Roles: granflowd (the daemon; granreplay plays the same part), operator
# (granctl, granview with commands: may publish rt/granflow/*/cmd/*), viewer
# (granview --read-only, granctl state/status/watch: may only subscribe).
#
# The CA keys (DIR/ca/*.key) sign; keep them off the plant machines. Each
# machine gets DIR/ca/*.pem, DIR/governance.p7s and its role's directory and
# TOML. Rerunning on a DIR that has keys refuses (exit 73): it never overwrites
# a key. Options: --days N (validity of certificates and grants, default 3650),
# --domains MIN-MAX (the DDS domains the governance and grants cover, default 0-232).
set -euo pipefail

usage() { echo "usage: make-pki.sh DIR [--days N] [--domains MIN-MAX]" >&2; exit 64; }
[ "$#" -ge 1 ] || usage
case "$1" in -h|--help) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; -*) usage ;; esac
dir=$1; shift
days=3650 domain_min=0 domain_max=232
while [ "$#" -gt 0 ]; do
  case "$1" in
    --days) [ "$#" -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] || usage; days=$2; shift 2 ;;
    --domains) [ "$#" -ge 2 ] && [[ "$2" =~ ^([0-9]+)-([0-9]+)$ ]] || usage
               domain_min=${BASH_REMATCH[1]} domain_max=${BASH_REMATCH[2]}
               [ "$domain_min" -le "$domain_max" ] && [ "$domain_max" -le 232 ] || usage; shift 2 ;;
    *) usage ;;
  esac
done
command -v openssl >/dev/null || { echo "make-pki: openssl not found (apt-get install openssl)" >&2; exit 69; }

roles=(granflowd operator viewer)
keys=("$dir/ca/identity_ca.key" "$dir/ca/permissions_ca.key")
for role in "${roles[@]}"; do keys+=("$dir/$role/key.pem"); done
existing=()
for key in "${keys[@]}"; do [ -e "$key" ] && existing+=("$key"); done
if [ "${#existing[@]}" -gt 0 ]; then
  echo "make-pki: refusing to overwrite existing keys: ${existing[*]} (remove DIR or choose another)" >&2
  exit 73
fi

umask 077
mkdir -p "$dir/ca" "${roles[@]/#/$dir/}"
log="$dir/ca/openssl.log"
ssl() { openssl "$@" 2>>"$log" || { echo "make-pki: openssl $1 failed; see $log" >&2; exit 70; }; }
random_serial() { echo "0x$(openssl rand -hex 16)"; }

# A self-signed CA certificate and its key.
make_ca() {  # name, common name, key usage
  ssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/ca/$1.key"
  ssl req -x509 -new -key "$dir/ca/$1.key" -sha256 -days "$days" -set_serial "$(random_serial)" \
    -subj "/O=granflow/CN=$2" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,$3" -out "$dir/ca/$1.pem"
}
make_ca identity_ca "granflow identity CA" keyCertSign,cRLSign
# The permissions CA signs the documents itself (S/MIME): digitalSignature too.
make_ca permissions_ca "granflow permissions CA" keyCertSign,cRLSign,digitalSignature

# A role's key and certificate, signed by the identity CA.
extensions="$dir/ca/participant.ext"
printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$extensions"
for role in "${roles[@]}"; do
  ssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/$role/key.pem"
  ssl req -new -key "$dir/$role/key.pem" -subj "/O=granflow/CN=$role" -out "$dir/$role/cert.csr"
  ssl x509 -req -in "$dir/$role/cert.csr" -CA "$dir/ca/identity_ca.pem" -CAkey "$dir/ca/identity_ca.key" \
    -set_serial "$(random_serial)" -days "$days" -sha256 -extfile "$extensions" -out "$dir/$role/cert.pem"
  rm -f "$dir/$role/cert.csr"
done
rm -f "$extensions"

# S/MIME (clear-signed, text/plain) by the permissions CA: what Fast DDS's
# builtin.Access-Permissions verifies.
sign() { ssl smime -sign -text -in "$1" -signer "$dir/ca/permissions_ca.pem" -inkey "$dir/ca/permissions_ca.key" -out "$2"; }

cat >"$dir/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- granflow domain governance (deploy/pki/make-pki.sh): every participant
     authenticated and allowed in by its permissions; discovery, liveliness,
     RTPS messages and topic data encrypted (AES-GCM). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>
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
sign "$dir/governance.xml" "$dir/governance.p7s"

# Topic names as Fast DDS sees them (service/dds/topic_names.cc: granflow's DDS
# names start with rt/); '*' matches any characters, '/' included.
topics() { for t in "$@"; do printf '            <topic>rt/granflow/*/%s</topic>\n' "$t"; done; }
# What the daemon (and granreplay) publishes, and the others read.
readable=$(topics ack/boundary ack/replay state/boundary fields particles status)
not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
write_permissions() {  # role, publish topics (XML or empty), subscribe topics (XML)
  local role=$1 subject publish=""
  subject=$(openssl x509 -in "$dir/$role/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  [ -n "$2" ] && publish="        <publish>
          <topics>
$2
          </topics>
        </publish>
"
  cat >"$dir/$role/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- granflow permissions of the role '$role' (deploy/pki/make-pki.sh) -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$role">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>
$publish        <subscribe>
          <topics>
$3
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$dir/$role/permissions.xml" "$dir/$role/permissions.p7s"
}
write_permissions granflowd "$readable" "$(topics cmd/boundary cmd/replay)"
write_permissions operator "$(topics cmd/boundary cmd/replay)" "$readable"
write_permissions viewer "" "$readable"

# One --dds-config per role; paths are relative to the TOML's directory.
for role in "${roles[@]}"; do
  cat >"$dir/$role.toml" <<EOF
# --dds-config of the role '$role' (deploy/pki/make-pki.sh; docs/dds.md).
# Add the plant's network here (interfaces, discovery_peers, ...).
[dds]

[dds.security]
identity_ca = "ca/identity_ca.pem"
identity_certificate = "$role/cert.pem"
private_key = "$role/key.pem"
permissions_ca = "ca/permissions_ca.pem"
governance = "governance.p7s"
permissions = "$role/permissions.p7s"
EOF
done
chmod 644 "$dir"/*.toml "$dir"/*.xml "$dir"/*.p7s "$dir"/ca/*.pem "$dir"/*/cert.pem "$dir"/*/permissions.*
chmod 755 "$dir" "$dir/ca" "${roles[@]/#/$dir/}"
rm -f "$log"
echo "make-pki: wrote $dir (CA keys in $dir/ca/*.key: keep them off the plant machines)"
