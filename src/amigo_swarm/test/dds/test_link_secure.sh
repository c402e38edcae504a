#!/usr/bin/env bash
# DDS Security of the swarm link (issue 8 item 3), on loopback with a guarded configuration.
# Generates, at run time into a temporary directory, the swarm's CA, identities for the mothership
# and a robot, a governance document (no unauthenticated participants, join/read/write access
# control, everything encrypted) and permissions, both S/MIME-signed by the CA; plus an intruder CA
# with its own identity and self-consistent signed policy.
#   1. control: without security, a listener does receive the mothership's samples (the counter works)
#   2. secure pair: the robot receives every command (seq 1..N), the mothership the robot's telemetry
#   3. at the same time an uncertified listener (no security) and an intruder (other CA) receive
#      0 samples, and the commands they inject never reach the robot (0 foreign commands).
# Usage: test_link_secure.sh /path/to/amigo_link_node
set -euo pipefail
NODE="${1:?usage: $0 /path/to/amigo_link_node}"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=security_lib.sh
source "$HERE/security_lib.sh"
command -v openssl >/dev/null || { echo "SKIP: openssl not installed"; exit 77; }
amigo_dds_plugin_dir >/dev/null || { echo "FAIL: Cyclone DDS security plugins not found"; exit 1; }

D="$(mktemp -d /tmp/amigo_link_secure.XXXXXX)"
PIDS=()
cleanup() {
  local p
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$D"
}
trap cleanup EXIT INT TERM

DOMAIN=$(( 10 + $$ % 200 ))
N=10
unset CYCLONEDDS_URI

amigo_make_ca "$D" AMIGO
amigo_make_identity "$D" AMIGO mothership
amigo_make_identity "$D" AMIGO amigo1
amigo_make_policy "$D" AMIGO "mothership amigo1"
amigo_make_ca "$D" ROGUE
amigo_make_identity "$D" ROGUE intruder
amigo_make_policy "$D" ROGUE "intruder"
openssl verify -CAfile "$D/AMIGO_ca.pem" "$D/mothership.pem" >/dev/null
if openssl verify -CAfile "$D/AMIGO_ca.pem" "$D/intruder.pem" >/dev/null 2>&1; then
  echo "FAIL: the intruder's certificate verifies against the swarm CA"; exit 1
fi

amigo_dds_config 127.0.0.1 127.0.0.1 >"$D/plain.xml"
amigo_dds_config 127.0.0.1 127.0.0.1 "$(amigo_security_xml "$D" AMIGO mothership)" >"$D/mothership.xml"
amigo_dds_config 127.0.0.1 127.0.0.1 "$(amigo_security_xml "$D" AMIGO amigo1)" >"$D/amigo1.xml"
amigo_dds_config 127.0.0.1 127.0.0.1 "$(amigo_security_xml "$D" ROGUE intruder)" >"$D/intruder.xml"

fail=0
check() { # check DESCRIPTION PYTHON-EXPR
  if python3 - "$D" <<PY
import json, sys
d = sys.argv[1]
r = lambda n: json.load(open(f"{d}/{n}.json"))
ok = bool($2)
sys.exit(0 if ok else 1)
PY
  then echo "ok   - $1"; else echo "FAIL - $1"; fail=1; fi
}

echo "# 1. control without security (domain $DOMAIN)"
"$NODE" listen --duration 4 --config "$D/plain.xml" --domain "$DOMAIN" >"$D/ctl_listen.json" 2>"$D/ctl_listen.err" & PIDS+=($!)
"$NODE" mothership --robot amigo1 --commands 5 --period 0.2 --duration 4 --config "$D/plain.xml" --domain "$DOMAIN" \
  >"$D/ctl_m.json" 2>"$D/ctl_m.err"
wait "${PIDS[@]}"; PIDS=()
check "an unsecured listener hears an unsecured mothership (samples > 0)" 'r("ctl_listen")["samples_received"] > 0'

DOMAIN=$(( DOMAIN + 1 ))
echo "# 2-3. secure pair with an uncertified listener and an intruder (domain $DOMAIN)"
"$NODE" robot --name amigo1 --duration 9 --config "$D/amigo1.xml" --domain "$DOMAIN" >"$D/robot.json" 2>"$D/robot.err" & PIDS+=($!)
"$NODE" listen --inject-robot amigo1 --duration 9 --config "$D/plain.xml" --domain "$DOMAIN" >"$D/listen.json" 2>"$D/listen.err" & PIDS+=($!)
"$NODE" listen --inject-robot amigo1 --duration 9 --config "$D/intruder.xml" --domain "$DOMAIN" >"$D/intruder.json" 2>"$D/intruder.err" & PIDS+=($!)
"$NODE" mothership --robot amigo1 --commands "$N" --period 0.3 --duration 9 --config "$D/mothership.xml" --domain "$DOMAIN" \
  >"$D/mothership.json" 2>"$D/mothership.err"
wait "${PIDS[@]}"; PIDS=()
for f in robot listen intruder mothership; do echo "  $f: $(cat "$D/$f.json")"; done
check "secure robot received every command 1..$N" "r('robot')['commands_received'] == $N and r('robot')['last_command_seq'] == $N"
check "secure mothership received the robot's telemetry" 'r("mothership")["telemetry_received"] > 0 and r("mothership")["robot_last_command_seq"] > 0'
check "uncertified listener received 0 samples" 'r("listen")["samples_received"] == 0 and r("listen")["matched_writers_max"] == 0'
check "intruder (other CA) received 0 samples" 'r("intruder")["samples_received"] == 0 and r("intruder")["matched_writers_max"] == 0'
check "the intruders did try to send" 'r("listen")["commands_injected"] > 0 and r("intruder")["commands_injected"] > 0'
check "no injected command reached the robot" 'r("robot")["foreign_commands"] == 0 and r("robot")["max_command_seq"] == '"$N"
check "the robot matched only the mothership's command writer" 'r("robot")["matched_writers_max"] == 1'
exit $fail
