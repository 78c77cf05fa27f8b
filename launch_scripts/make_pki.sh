#!/usr/bin/env bash
# A PKI for DDS Security (transport.security): an identity CA and a separate permissions CA, one
# identity per role (learner, actor, relabeler, observer), a governance that requires
# authentication, encrypts discovery, liveliness and every lfh topic's payloads, and (by default)
# every submessage of the small topics, and per-role permissions signed by the permissions CA:
#   learner    publishes PolicyWeights, WorkOrder, Status
#   actor      publishes TrajectoryGroup, Status
#   relabeler  publishes HindsightGroup, Status
#   observer   publishes Status (lfh-record, lfh-status, lfh-config and the other tools)
# and every role may read every lfh topic, in any partition (an experiment is a partition).
#
# The two CAs must stay separate: Cyclone 0.10's permissions check (CVE-2023-24011) accepts a
# permissions document signed by any certificate the permissions CA trusts, so with one CA for
# both every identity could sign itself more rights. Never sign an identity with the
# permissions CA. docs/SECURITY.md says what this protects and what it does not.
#
# Usage: launch_scripts/make_pki.sh DIR [DAYS]     (DIR holds every identity, for one host;
#        DIR/for-<role>/ one role's files for a host of several; DIR/ca/ the CA keys, offline)
#   LFH_PKI_DOMAINS="MIN MAX"  the DDS domain ids the governance and grants cover (default 0 230)
#   LFH_PKI_PROTECTION=bulk    (the default) every payload encrypted (AES-GCM: a forged or altered
#                              one is refused); the small topics (Status, HindsightGroup,
#                              WorkOrder) also their submessages; the bulk topics (TrajectoryGroup,
#                              PolicyWeights) not, nor any RTPS message: 0.3-0.5x plain where
#                              full is 0.1x (docs/SECURITY.md, docs/PERFORMANCE.md)
#                     =full    every RTPS message, every submessage and every payload encrypted
#                     =data    payloads encrypted, messages and submessages of no topic
set -euo pipefail
dir="${1:?usage: make_pki.sh DIR [DAYS]}"
days="${2:-365}"
read -r dmin dmax <<< "${LFH_PKI_DOMAINS:-0 230}"
# wire: the RTPS messages' protection and the small topics' submessages'; bulk: the submessages'
# of TrajectoryGroup and PolicyWeights, the samples of tens of MiB.
case "${LFH_PKI_PROTECTION:-bulk}" in
  bulk) wire=NONE small=ENCRYPT bulk=NONE ;;
  full) wire=ENCRYPT small=ENCRYPT bulk=ENCRYPT ;;
  data) wire=NONE small=NONE bulk=NONE ;;
  *) echo "make_pki: LFH_PKI_PROTECTION must be bulk, full or data, not '$LFH_PKI_PROTECTION'" >&2; exit 2 ;;
esac
roles="learner actor relabeler observer"
command -v openssl > /dev/null || { echo "make_pki: openssl is not installed (apt-get install openssl)" >&2; exit 2; }
mkdir -p "$dir"
cd "$dir"
umask 077

# Cyclone 0.10 takes EC P-256 or RSA-2048 keys.
new_key() { openssl ecparam -name prime256v1 -genkey -noout -out "$1"; }
new_ca() {  # new_ca NAME CN
  new_key "$1.key"
  openssl req -x509 -new -key "$1.key" -sha256 -days "$days" -subj "/O=lfh/CN=$2" \
    -addext "basicConstraints=critical,CA:TRUE" -out "$1.pem" 2> /dev/null
}
new_ca identity_ca lfh-identity-ca
new_ca permissions_ca lfh-permissions-ca
printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > leaf.cnf
for r in $roles; do
  new_key "$r.key"
  openssl req -new -key "$r.key" -subj "/O=lfh/CN=lfh-$r" -out "$r.csr"
  openssl x509 -req -in "$r.csr" -CA identity_ca.pem -CAkey identity_ca.key -set_serial "0x$(openssl rand -hex 8)" \
    -sha256 -days "$days" -extfile leaf.cnf -out "$r.pem" 2> /dev/null
  rm -f "$r.csr"
done
rm -f leaf.cnf

domains="<domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>"
cat > governance.xml << XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$wire</rtps_protection_kind>
      <topic_access_rules>
$(for t in lfh/TrajectoryGroup lfh/PolicyWeights "lfh/*"; do
  [ "$t" = "lfh/*" ] && meta=$small || meta=$bulk
  cat << RULE
        <topic_rule>
          <topic_expression>$t</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$meta</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
RULE
done)
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML

publishes() {
  case "$1" in
    learner) echo "lfh/PolicyWeights lfh/WorkOrder lfh/Status" ;;
    actor) echo "lfh/TrajectoryGroup lfh/Status" ;;
    relabeler) echo "lfh/HindsightGroup lfh/Status" ;;
    observer) echo "lfh/Status" ;;
  esac
}
not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%SZ)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%SZ)
permissions() {  # permissions ROLE: the grant of lfh-ROLE
  local topics="" t
  for t in $(publishes "$1"); do topics="$topics<topic>$t</topic>"; done
  cat << XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="lfh_$1">
      <subject_name>CN=lfh-$1,O=lfh</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domains
        <publish><topics>$topics</topics><partitions><partition>*</partition></partitions></publish>
        <subscribe><topics><topic>lfh/*</topic></topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
}
# Clear-signed S/MIME with -text: the form Cyclone's access control verifies.
sign() { openssl smime -sign -text -in "$1" -out "$2" -signer permissions_ca.pem -inkey permissions_ca.key; }
sign governance.xml governance.p7s
for r in $roles; do
  permissions "$r" > "permissions_$r.xml"
  sign "permissions_$r.xml" "permissions_$r.p7s"
done
chmod 644 ./*.pem ./*.xml ./*.p7s
# The CA keys sign, nothing else needs them: ca/ stays offline. A host of several gets only its
# role's folder: the CA certificates, the governance and that one identity.
mkdir -p ca
mv identity_ca.key permissions_ca.key ca/
for r in $roles; do
  mkdir -p "for-$r"
  cp identity_ca.pem permissions_ca.pem governance.p7s "$r.pem" "$r.key" "permissions_$r.p7s" "for-$r/"
done
echo "make_pki: $(pwd): identities ${roles// /, }; domains $dmin-$dmax; valid $days days;" \
  "CA keys in ca/ (keep offline); a host of one role needs only for-<role>/"
