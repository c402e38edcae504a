# Shared helpers of the link's script tests (sourced, not run): Cyclone DDS configurations and the
# swarm's DDS Security material (CA, identities, signed governance and permissions), all generated
# at run time into a temporary directory with openssl.

# the directory of Debian's builtin security plugins (libddsc0debian ships them)
amigo_dds_plugin_dir() {
  local f
  for f in /usr/lib/*/libddsc0debian/libdds_security_auth.so /usr/lib/*/libdds_security_auth.so /usr/lib/libdds_security_auth.so; do
    [ -f "$f" ] && { dirname "$f"; return 0; }
  done
  return 1
}

# amigo_dds_config IFACE PEER [SECURITY_XML] : a guarded configuration (multicast off, unicast peer)
amigo_dds_config() {
  local iface="$1" peer="$2" sec="${3:-}" ifattr
  case "$iface" in
    [0-9]*) ifattr="address=\"$iface\"" ;;
    *) ifattr="name=\"$iface\"" ;;
  esac
  cat <<XML
<CycloneDDS><Domain id="any">
  <General><Interfaces><NetworkInterface $ifattr/></Interfaces><AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
    <Peers><Peer address="$peer"/></Peers></Discovery>
  $sec
</Domain></CycloneDDS>
XML
}

# amigo_make_ca DIR NAME : self-signed CA DIR/NAME_ca.{pem,key}
amigo_make_ca() {
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 \
    -keyout "$1/$2_ca.key" -out "$1/$2_ca.pem" -subj "/C=NL/O=$2/CN=$2 CA" 2>/dev/null
}

# amigo_make_identity DIR CA CN : DIR/CN.{pem,key} signed by DIR/CA_ca
amigo_make_identity() {
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout "$1/$3.key" -out "$1/$3.csr" \
    -subj "/C=NL/O=$2/CN=$3" 2>/dev/null
  openssl x509 -req -in "$1/$3.csr" -CA "$1/$2_ca.pem" -CAkey "$1/$2_ca.key" -CAcreateserial -days 2 \
    -out "$1/$3.pem" 2>/dev/null
}

# amigo_make_policy DIR CA "CN1 CN2 ..." : governance + permissions for those identities, signed (S/MIME) by CA
amigo_make_policy() {
  local dir="$1" ca="$2" names="$3" n
  cat >"$dir/${ca}_governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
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
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    for n in $names; do
      cat <<XML
    <grant name="$n">
      <subject_name>CN=$n,O=$ca,C=NL</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2100-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
XML
    done
    echo '  </permissions>'
    echo '</dds>'
  } >"$dir/${ca}_permissions.xml"
  openssl smime -sign -in "$dir/${ca}_governance.xml" -text -out "$dir/${ca}_governance.p7s" \
    -signer "$dir/${ca}_ca.pem" -inkey "$dir/${ca}_ca.key" 2>/dev/null
  openssl smime -sign -in "$dir/${ca}_permissions.xml" -text -out "$dir/${ca}_permissions.p7s" \
    -signer "$dir/${ca}_ca.pem" -inkey "$dir/${ca}_ca.key" 2>/dev/null
}

# amigo_security_xml DIR CA CN : the <Security> element of identity CN under CA's policy
amigo_security_xml() {
  local d="$1" ca="$2" cn="$3" pd
  pd="$(amigo_dds_plugin_dir)"
  cat <<XML
<Security>
    <Authentication>
      <Library path="$pd/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
      <IdentityCA>file:$d/${ca}_ca.pem</IdentityCA>
      <IdentityCertificate>file:$d/$cn.pem</IdentityCertificate>
      <PrivateKey>file:$d/$cn.key</PrivateKey>
    </Authentication>
    <AccessControl>
      <Library path="$pd/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
      <PermissionsCA>file:$d/${ca}_ca.pem</PermissionsCA>
      <Governance>file:$d/${ca}_governance.p7s</Governance>
      <Permissions>file:$d/${ca}_permissions.p7s</Permissions>
    </AccessControl>
    <Cryptographic>
      <Library path="$pd/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
    </Cryptographic>
  </Security>
XML
}

# json_get FILE KEY : a number from a flat JSON report
json_get() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }
