#!/bin/sh
# Makes a site's DDS Security files (OMG DDS Security 1.1, as Cyclone DDS's dds_security_auth,
# dds_security_ac and dds_security_crypto plugins take them) with openssl:
#   - an identity CA and a permissions CA (EC prime256v1), each self-signed;
#   - one identity per process role: a certificate from the identity CA and its private key;
#   - the governance document (who may join, what is encrypted or signed) and one permissions
#     document per identity (which topics it may write and read), each S/MIME-signed by the
#     permissions CA.
# The roles and their topics are in docs/security.md; what the programs read is OUT_DIR minus ca/.
#
# usage: toolchain/security.sh OUT_DIR [--site NAME] [--country CC] [--days N]
#            [--not-before YYYYMMDDHHMMSSZ --not-after YYYYMMDDHHMMSSZ] [--ca DIR]
#            [--identity NAME:ROLE]... [--domains MIN-MAX]
#   --site       the organisation in every certificate's subject (default bimanual-site)
#   --days       validity of the identities and permissions from now (default 365); the CAs get 10x
#   --not-before/--not-after  an explicit validity window instead of --days (UTC)
#   --ca DIR     issue from the CAs of an existing site (DIR/ca/): new identities or a rotation,
#                without re-making the CAs every participant trusts
#   --identity   NAME:ROLE, ROLE one of controller, station, observer (default: controller:controller
#                station:station observer:observer); repeat for more
#   --domains    the DDS domain ids the documents cover (default 0-230)
set -eu

die() { echo "security.sh: $*" >&2; exit 2; }
[ $# -ge 1 ] || die "usage: toolchain/security.sh OUT_DIR [options] (see the header of this file)"
out=$1; shift
site=bimanual-site; country=DE; days=365; not_before=; not_after=; ca_from=; identities=
dmin=0; dmax=230
while [ $# -gt 0 ]; do
  case $1 in
    --site) site=${2:?--site needs a name}; shift 2 ;;
    --country) country=${2:?--country needs a code}; shift 2 ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --not-before) not_before=${2:?--not-before needs YYYYMMDDHHMMSSZ}; shift 2 ;;
    --not-after) not_after=${2:?--not-after needs YYYYMMDDHHMMSSZ}; shift 2 ;;
    --ca) ca_from=${2:?--ca needs a site folder}; shift 2 ;;
    --identity) identities="$identities ${2:?--identity needs NAME:ROLE}"; shift 2 ;;
    --domains) dmin=${2%-*}; dmax=${2#*-}; shift 2 ;;
    *) die "unknown option '$1'" ;;
  esac
done
case $days in ''|*[!0-9]*) die "--days must be a whole number of days, not '$days'" ;; esac
[ -n "$identities" ] || identities="controller:controller station:station observer:observer"
if [ -n "$not_before$not_after" ]; then
  [ -n "$not_before" ] && [ -n "$not_after" ] || die "--not-before and --not-after go together"
else
  not_before=$(date -u +%Y%m%d%H%M%SZ)
  not_after=$(date -u -d "+$days days" +%Y%m%d%H%M%SZ)
fi
# The permissions' validity: the same window, as xs:dateTime.
iso() { echo "$1" | sed 's/^\(....\)\(..\)\(..\)\(..\)\(..\)\(..\)Z$/\1-\2-\3T\4:\5:\6/'; }

mkdir -p "$out/ca"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# --- the two CAs --------------------------------------------------------------------------------
make_ca() {  # name file-stem
  openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/$2_key.pem"
  chmod 600 "$out/ca/$2_key.pem"
  openssl req -x509 -new -key "$out/ca/$2_key.pem" -sha256 -days $((days * 10 + 1)) \
    -subj "/C=$country/O=$site/CN=$site $1" -out "$out/ca/$2.pem"
}
if [ -n "$ca_from" ]; then
  for f in identity_ca.pem identity_ca_key.pem permissions_ca.pem permissions_ca_key.pem; do
    [ -r "$ca_from/ca/$f" ] || die "--ca $ca_from: no readable ca/$f"
    [ "$ca_from" -ef "$out" ] || cp "$ca_from/ca/$f" "$out/ca/$f"
  done
else
  make_ca "Identity CA" identity_ca
  make_ca "Permissions CA" permissions_ca
fi
cp "$out/ca/identity_ca.pem" "$out/identity_ca.pem"
cp "$out/ca/permissions_ca.pem" "$out/permissions_ca.pem"

# openssl ca (not x509 -req) because it takes an explicit validity window.
cat > "$work/ca.cnf" <<EOF
[ ca ]
default_ca = site
[ site ]
database = $work/index.txt
new_certs_dir = $work
serial = $work/serial
default_md = sha256
policy = any
unique_subject = no
copy_extensions = none
x509_extensions = identity
[ any ]
countryName = optional
organizationName = optional
commonName = supplied
[ identity ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
EOF
: > "$work/index.txt"
openssl rand -hex 16 > "$work/serial"

sign() {  # in.xml out.p7s
  openssl smime -sign -text -in "$1" -out "$2" -signer "$out/ca/permissions_ca.pem" \
    -inkey "$out/ca/permissions_ca_key.pem"
}

# --- governance: nobody unauthenticated joins; commands and device states encrypted, the rest
# signed (docs/security.md says why and what it costs) ---------------------------------------------
topic_rule() {  # expression protection
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
EOF
}
{
  cat <<EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
  topic_rule "rt/bimanual/command" ENCRYPT
  topic_rule "rt/bimanual/remote_device" ENCRYPT
  topic_rule "*" SIGN
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} > "$out/governance.xml"
sign "$out/governance.xml" "$out/governance.p7s"

# --- identities and their permissions ------------------------------------------------------------
telemetry="rt/bimanual/arm_state rt/bimanual/object_state rt/bimanual/seiko_status
  rt/bimanual/loop_stats rt/bimanual/events rt/bimanual/command_status rt/bimanual/remote_feedback"
commands="rt/bimanual/command rt/bimanual/remote_device"
topics_xml() { for t in $1; do printf '            <topic>%s</topic>\n' "$t"; done; }
rule() {  # publish|subscribe topics
  [ -n "$2" ] || return 0
  printf '          <%s>\n            <topics>\n%s\n            </topics>\n          </%s>\n' \
    "$1" "$(topics_xml "$2")" "$1"
}
for spec in $identities; do
  name=${spec%%:*}; role=${spec#*:}
  case $role in
    controller) pub=$telemetry; sub=$commands ;;
    station) pub=$commands; sub=$telemetry ;;
    observer) pub=; sub="$telemetry $commands" ;;
    *) die "--identity $spec: the role must be controller, station or observer" ;;
  esac
  case $name in ''|*[!A-Za-z0-9_-]*) die "--identity $spec: a name is letters, digits, _ and -" ;; esac
  d="$out/$name"
  mkdir -p "$d"
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/identity_key.pem"
  chmod 600 "$d/identity_key.pem"
  openssl req -new -key "$d/identity_key.pem" -subj "/C=$country/O=$site/CN=$name" -out "$work/$name.csr"
  openssl ca -batch -notext -preserveDN -config "$work/ca.cnf" -cert "$out/ca/identity_ca.pem" \
    -keyfile "$out/ca/identity_ca_key.pem" -in "$work/$name.csr" -out "$d/identity.pem" \
    -startdate "$not_before" -enddate "$not_after" 2> "$work/ca.log" || { cat "$work/ca.log" >&2; exit 1; }
  subject=$(openssl x509 -in "$d/identity.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  {
    cat <<EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$(iso "$not_before")</not_before>
        <not_after>$(iso "$not_after")</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
EOF
    rule publish "$pub"
    rule subscribe "$sub"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "$d/permissions.xml"
  sign "$d/permissions.xml" "$d/permissions.p7s"
  echo "security.sh: $name ($role): $subject, valid $not_before to $not_after"
done
echo "security.sh: site '$site' in $out; install all but $out/ca/ (the CA keys stay offline)"
