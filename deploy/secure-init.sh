#!/usr/bin/env bash
# deploy/secure-init.sh [--force] [DIR] — the DDS Security material of the `secure` profile
# (./quadmpc secure init runs it). With Debian's openssl it makes, in DIR:
#   ca_cert.pem, ca_key.pem         the CA (ECDSA P-256, self-signed, 10 years): it signs the
#                                   identities, the governance and the permissions
#   <role>_cert.pem, <role>_key.pem one identity per role (sim bridge service teleop
#                                   mission monitor), CN=quadmpc-<role>,O=quadmpc
#   governance.xml, governance.p7s  what the domain protects (signed S/MIME: the .p7s is what
#                                   the participants load)
#   permissions.xml, permissions.p7s  what each role may publish and subscribe (signed)
# DIR defaults to $QUADMPC_SECURE_DIR, else ${XDG_CONFIG_HOME:-~/.config}/quadmpc/secure:
# per user and outside any source tree, so the keys are never committed by accident.
# An existing DIR is refused unless --force (which replaces the files it makes).
set -euo pipefail

say() { printf '[quadmpc] %s\n' "$*" >&2; }
die() { printf '[quadmpc] error: %s\n' "$*" >&2; exit 1; }

ROLES=(sim bridge service teleop mission monitor)
DOMAINS_MAX=232   # idl/dds/options.h kMaxDomainId

force=0
dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "secure init: unknown option '$1' (usage: ./quadmpc secure init [--force] [DIR])" ;;
    *) [ -z "$dir" ] || die "secure init: one DIR only (got '$dir' and '$1')"; dir=$1 ;;
  esac
  shift
done
[ -n "$dir" ] || dir=${QUADMPC_SECURE_DIR:-${XDG_CONFIG_HOME:-$HOME/.config}/quadmpc/secure}

command -v openssl >/dev/null \
  || die "secure init needs openssl, which is not installed: apt-get install openssl"
if [ -e "$dir" ] && [ "$force" = 0 ]; then
  die "secure init: '$dir' exists; refusing to overwrite its keys (add --force to replace them)"
fi
mkdir -p "$dir"
chmod 700 "$dir"
dir=$(cd "$dir" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

ssl() {  # openssl quietly; its output only when it fails
  if ! openssl "$@" >"$work/openssl.log" 2>&1; then
    cat "$work/openssl.log" >&2
    die "openssl $1 failed"
  fi
}

# ---------------------------------------------------------------- CA and identities
ssl ecparam -name prime256v1 -out "$work/ec.param"
ssl req -x509 -nodes -days 3650 -newkey "ec:$work/ec.param" -subj "/O=quadmpc/CN=quadmpc-ca" \
  -keyout "$dir/ca_key.pem" -out "$dir/ca_cert.pem"
for role in "${ROLES[@]}"; do
  ssl req -new -nodes -newkey "ec:$work/ec.param" -subj "/O=quadmpc/CN=quadmpc-$role" \
    -keyout "$dir/${role}_key.pem" -out "$work/$role.csr"
  ssl x509 -req -days 3650 -in "$work/$role.csr" -CA "$dir/ca_cert.pem" -CAkey "$dir/ca_key.pem" \
    -set_serial "0x$(openssl rand -hex 8)" -out "$dir/${role}_cert.pem"
done
chmod 600 "$dir"/*_key.pem

# ---------------------------------------------------------------- governance
# Every participant must authenticate and be allowed to join; discovery and liveliness
# travel encrypted (topic names and endpoints are not visible to strangers); every RTPS
# message is signed (a stranger cannot inject heartbeats, acknacks or gaps); every topic's
# payload is encrypted and its reads and writes are checked against the permissions.
cat >"$dir/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>$DOMAINS_MAX</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

# ---------------------------------------------------------------- permissions
# What each role's job needs (DESIGN.md §4); anything else is denied.
# The sensors come from the sim or from the robot bridge (quadmpc-bridge: a real robot's
# SensorState; only the sim has a ground truth, RobotState). Operators (teleop, mission)
# may publish the e-stop; the service, the sim and the bridge act on it; a monitor only
# reads. The bridge's other side, the robot's own DDS network, is plain (no grants).
declare -A PUBLISH=(
  [sim]="robot_state sensor_state"
  [bridge]="sensor_state bridge_status"
  [service]="joint_command foot_forces controller_status"
  [teleop]="gait_command estop"
  [mission]="gait_command estop"
  [monitor]=""
)
declare -A SUBSCRIBE=(
  [sim]="joint_command estop"
  [bridge]="joint_command estop"
  [service]="robot_state sensor_state gait_command estop"
  [teleop]="robot_state controller_status foot_forces gait_command"
  [mission]="robot_state sensor_state joint_command foot_forces controller_status"
  [monitor]="robot_state sensor_state gait_command joint_command foot_forces controller_status
             estop bridge_status"
)
topics_xml() {  # topics_xml publish|subscribe "name name ..."
  local kind=$1 t
  [ -n "$2" ] || return 0
  printf '        <%s><topics>' "$kind"
  for t in $2; do printf '<topic>quadmpc/%s</topic>' "$t"; done
  printf '</topics></%s>\n' "$kind"
}
not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)   # a day of clock skew between hosts
not_after=$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)
{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
EOF
  for role in "${ROLES[@]}"; do
    subject=$(openssl x509 -noout -subject -nameopt RFC2253 -in "$dir/${role}_cert.pem")
    subject=${subject#subject=}
    cat <<EOF
    <grant name="quadmpc_$role">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>$DOMAINS_MAX</max></id_range></domains>
EOF
    topics_xml publish "${PUBLISH[$role]}"
    topics_xml subscribe "${SUBSCRIBE[$role]}"
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
  done
  cat <<EOF
  </permissions>
</dds>
EOF
} >"$dir/permissions.xml"

for doc in governance permissions; do
  ssl smime -sign -text -in "$dir/$doc.xml" -out "$dir/$doc.p7s" \
    -signer "$dir/ca_cert.pem" -inkey "$dir/ca_key.pem"
  ssl smime -verify -in "$dir/$doc.p7s" -CAfile "$dir/ca_cert.pem" -out /dev/null
done

say "secure init: DDS Security material in $dir"
say "  CA             ca_cert.pem (public), ca_key.pem (secret: it can mint identities)"
for role in "${ROLES[@]}"; do
  say "  $(printf '%-14s' "$role") ${role}_cert.pem, ${role}_key.pem  (CN=quadmpc-$role; publishes: ${PUBLISH[$role]:-nothing})"
done
say "  governance.p7s authentication required; discovery, liveliness encrypted; RTPS signed; data encrypted"
say "  permissions.p7s per-role publish/subscribe grants (permissions.xml is the readable copy)"
say "use it: --profile secure (QUADMPC_PROFILE=secure) with QUADMPC_SECURE_DIR=$dir"
