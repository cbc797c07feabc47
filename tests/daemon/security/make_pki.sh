#!/bin/sh
# Makes a test PKI for gravitas' DDS Security mode with openssl, in OUTDIR:
#   ca/                    the two CAs' keys (identity CA, permissions CA); keep them off the hosts
#   governance.xml         the domain's rules: join access control, everything encrypted
#   daemon/ operator/ monitor/
#                          one directory per identity, each with the six files a participant
#                          needs: identity_ca.pem cert.pem key.pem permissions_ca.pem
#                          governance.p7s permissions.p7s (and permissions.xml, unsigned)
# daemon:   publishes the daemon's topics, subscribes to the command requests
# operator: publishes command requests; reads replies, health, results, progress, diagnostics
# monitor:  reads health only
#
#   make_pki.sh OUTDIR [DAYS]      (DAYS: validity, default 365)
#
# A test PKI: the CA keys are unencrypted and the subjects are fixed. For a real deployment use
# your own CA and subjects; docs/DAEMON.md says what each file is.
set -eu

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: make_pki.sh OUTDIR [DAYS]" >&2
  exit 2
fi
out=$1
days=${2:-365}
mkdir -p "$out/ca"
cd "$out"
umask 077

# Elliptic-curve keys (ECDSA P-256): PKI-DH accepts them and RSA-2048.
newkey() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

# The permissions CA signs the S/MIME documents itself, as Fast DDS expects (it verifies them
# against that certificate), so its key usage includes digitalSignature.
make_ca() {  # name file subject
  newkey "ca/$1_key.pem"
  openssl req -x509 -new -key "ca/$1_key.pem" -days "$days" -subj "$3" -out "$2" \
    -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
}
make_ca identity identity_ca.pem "/O=gravitas test/CN=gravitas test identity CA"
make_ca permissions permissions_ca.pem "/O=gravitas test/CN=gravitas test permissions CA"

printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > ca/leaf.ext

topics() {  # the <topic> elements of the names given
  for topic in "$@"; do printf '            <topic>%s</topic>\n' "$topic"; done
}

not_before=$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

# identity publish-topics subscribe-topics (space-separated lists; "" for none)
make_identity() {
  mkdir -p "$1"
  newkey "$1/key.pem"
  openssl req -new -key "$1/key.pem" -subj "/O=gravitas test/CN=gravitas-$1" -out "$1/req.pem"
  openssl x509 -req -in "$1/req.pem" -CA identity_ca.pem -CAkey ca/identity_key.pem \
    -set_serial "0x$(openssl rand -hex 8)" -days "$days" -extfile ca/leaf.ext \
    -out "$1/cert.pem" 2>/dev/null
  rm "$1/req.pem"
  # Fast DDS matches the grant's subject with the certificate's in RFC 2253 form.
  subject=$(openssl x509 -in "$1/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  {
    cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="gravitas-$1">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
XML
    if [ -n "$2" ]; then
      # shellcheck disable=SC2086 # word splitting of the topic list is intended
      printf '        <publish>\n          <topics>\n%s\n          </topics>\n        </publish>\n' \
        "$(topics $2)"
    fi
    if [ -n "$3" ]; then
      # shellcheck disable=SC2086
      printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n        </subscribe>\n' \
        "$(topics $3)"
    fi
    cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  } > "$1/permissions.xml"
  openssl smime -sign -in "$1/permissions.xml" -text -out "$1/permissions.p7s" \
    -signer permissions_ca.pem -inkey ca/permissions_key.pem
  cp identity_ca.pem permissions_ca.pem governance.p7s "$1/"
}

cat > governance.xml <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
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
XML
openssl smime -sign -in governance.xml -text -out governance.p7s \
  -signer permissions_ca.pem -inkey ca/permissions_key.pem

health=gravitas/health
results="gravitas/calibration_result gravitas/active_calibration gravitas/progress rt/diagnostics"
request=gravitas/command/request
reply=gravitas/command/reply
make_identity daemon "$health $results $reply" "$request"
make_identity operator "$request" "$reply $health $results"
make_identity monitor "" "$health"
echo "make_pki.sh: test PKI in $(pwd): daemon/ operator/ monitor/ (valid $days days)"
