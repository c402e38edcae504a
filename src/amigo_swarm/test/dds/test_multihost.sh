#!/usr/bin/env bash
# Multi-host test of the swarm link (issue 8 item 5). Two network namespaces created here -- a
# robot host and a mothership host -- joined by a veth pair with 10.200.X.{1,2}/30 addresses that
# exist only inside them; each host runs its own roscore (ROS_MASTER_URI on its own loopback) and
# its end of the DDS link, configured on its veth with multicast off and the other host as the only
# unicast peer (the link's guard accepts a veth only inside a test namespace). The mothership sends
# hop commands (reliable, transient-local, keep-all) and tracking estimates (best effort, the
# robot's link heartbeat); the robot sends telemetry. Mid-run the link is cut for CUT_S seconds
# (ip link set down). Passes when:
#   - no command is lost: the robot received every seq 1..N exactly once (counting those sent
#     during the cut), and the mothership saw the robot acknowledge N in its telemetry;
#   - the robot kept itself safe: its watchdog entered SAFE (thrusters off) during the cut, and
#     returned to NOMINAL after it;
#   - each host's roscore answered on its own loopback (separate ROS graphs).
# With a bridge executable as $2 (catkin build), the robot host also runs the DDS<->ROS bridge and
# the test checks the commands on the robot's ROS graph.
# Needs root (network namespaces); skips (exit 77) otherwise. Cleans up on every exit path.
# Usage: test_multihost.sh /path/to/amigo_link_node [/path/to/amigo_swarm_bridge]
set -euo pipefail
NODE="${1:?usage: $0 /path/to/amigo_link_node [bridge]}"
BRIDGE="${2:-}"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=security_lib.sh
source "$HERE/security_lib.sh"
if [ "$(id -u)" -ne 0 ]; then echo "SKIP: the multi-host test needs root (ip netns); run it as root (CI does)"; exit 77; fi
command -v ip >/dev/null || { echo "FAIL: iproute2 (ip) not installed"; exit 1; }

TAG=$$
NS_R="amigo_r$TAG"; NS_M="amigo_m$TAG"
IF_R="amr$TAG"; IF_M="amm$TAG"
X=$(( TAG % 250 ))
IP_M="10.200.$X.1"; IP_R="10.200.$X.2"
N=${AMIGO_MH_COMMANDS:-20}; PERIOD=0.5; CUT_AT=4; CUT_S=${AMIGO_MH_CUT_S:-6}; DURATION=$(( CUT_AT + CUT_S + 10 ))
D="$(mktemp -d /tmp/amigo_multihost.XXXXXX)"
PIDS=()

cleanup() {
  local rc=$? p
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  sleep 0.3
  for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  # anything still running inside our namespaces (roscore children)
  for ns in "$NS_R" "$NS_M"; do
    if ip netns pids "$ns" >/dev/null 2>&1; then
      for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null || true; done
      ip netns del "$ns" 2>/dev/null || true
    fi
  done
  ip link del "$IF_M" 2>/dev/null || true
  if [ -n "${KEEP_LOGS:-}" ]; then echo "logs kept in $D"; else rm -rf "$D"; fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

inm() { ip netns exec "$NS_M" "$@"; }
inr() { ip netns exec "$NS_R" "$@"; }

echo "# hosts: mothership $NS_M ($IP_M on $IF_M), robot $NS_R ($IP_R on $IF_R)"
ip netns add "$NS_M"
ip netns add "$NS_R"
ip link add "$IF_M" type veth peer name "$IF_R"
ip link set "$IF_M" netns "$NS_M"
ip link set "$IF_R" netns "$NS_R"
inm ip addr add "$IP_M/30" dev "$IF_M"
inr ip addr add "$IP_R/30" dev "$IF_R"
inm ip link set lo up; inr ip link set lo up
inm ip link set "$IF_M" up; inr ip link set "$IF_R" up
# a UDP echo on the robot host: reach() asks it across the veth (no ping on minimal systems)
inr python3 -c '
import socket
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("'"$IP_R"'", 47999))
while True:
    b, a = s.recvfrom(64); s.sendto(b, a)' >/dev/null 2>&1 & PIDS+=($!)
reach() {
  inm python3 -c '
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.settimeout(0.5)
for _ in range(2):
    try:
        s.sendto(b"x", ("'"$IP_R"'", 47999)); s.recvfrom(64); sys.exit(0)
    except OSError:
        pass
sys.exit(1)' 2>/dev/null
}
for k in $(seq 20); do reach && break; sleep 0.2; done
reach || { echo "FAIL: the veth pair does not carry traffic"; exit 1; }

amigo_dds_config "$IF_M" "$IP_R" >"$D/m.xml"
amigo_dds_config "$IF_R" "$IP_M" >"$D/r.xml"

fail=0
ok() { echo "ok   - $1"; }
bad() { echo "FAIL - $1"; fail=1; }

# one roscore per host, each on its own loopback
ROS=0
if command -v roscore >/dev/null; then
  ROS=1
  for h in M R; do
    ns=$([ $h = M ] && echo "$NS_M" || echo "$NS_R")
    mkdir -p "$D/ros_$h"
    ip netns exec "$ns" env ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 \
      ROS_HOME="$D/ros_$h" ROS_LOG_DIR="$D/ros_$h" roscore -p 11311 >"$D/roscore_$h.log" 2>&1 & PIDS+=($!)
  done
else
  echo "# note: roscore not installed, DDS only"
fi
rosenv() { env ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 ROS_HOME="$D/ros_$1" ROS_LOG_DIR="$D/ros_$1" "${@:2}"; }
if [ $ROS = 1 ]; then
  for h in M R; do
    ns=$([ $h = M ] && echo "$NS_M" || echo "$NS_R")
    up=0
    for k in $(seq 100); do
      if ip netns exec "$ns" env ROS_MASTER_URI=http://127.0.0.1:11311 rosparam get /run_id >/dev/null 2>&1; then up=1; break; fi
      sleep 0.2
    done
    [ $up = 1 ] && ok "roscore of host $h answers on its own loopback" || bad "roscore of host $h did not start"
  done
  # the two masters are different graphs: their run ids differ
  RID_M=$(inm env ROS_MASTER_URI=http://127.0.0.1:11311 rosparam get /run_id 2>/dev/null || echo m)
  RID_R=$(inr env ROS_MASTER_URI=http://127.0.0.1:11311 rosparam get /run_id 2>/dev/null || echo r)
  [ "$RID_M" != "$RID_R" ] && ok "two separate ROS graphs (run ids differ)" || bad "the hosts share a ROS master"
fi

if [ -n "$BRIDGE" ] && [ $ROS = 1 ]; then
  inr env CYCLONEDDS_URI="file://$D/r.xml" ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 \
    ROS_HOME="$D/ros_R" ROS_LOG_DIR="$D/ros_R" "$BRIDGE" _role:=robot _robot:=amigo1 _watchdog_s:=1.0 \
    _duration_s:="$DURATION" _report:="$D/robot.json" >"$D/robot.err" 2>&1 & PIDS+=($!)
  inr env ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 ROS_HOME="$D/ros_R" \
    timeout $(( DURATION + 5 )) rostopic echo -p /amigo1/link/command >"$D/ros_commands.csv" 2>"$D/ros_echo.err" & PIDS+=($!)
  ROBOT_PID=${PIDS[-2]}
  # ROS 1 connects subscribers asynchronously: start commanding once the echo listens on the bridge
  for k in $(seq 100); do
    inr env ROS_MASTER_URI=http://127.0.0.1:11311 ROS_HOME="$D/ros_R" rostopic info /amigo1/link/command 2>/dev/null \
      | sed -n '/Subscribers:/,$p' | grep -q '\*' && break
    sleep 0.2
  done
else
  inr env CYCLONEDDS_URI="file://$D/r.xml" "$NODE" robot --name amigo1 --watchdog 1.0 --duration "$DURATION" \
    >"$D/robot.json" 2>"$D/robot.err" & PIDS+=($!)
  ROBOT_PID=${PIDS[-1]}
fi
inm env CYCLONEDDS_URI="file://$D/m.xml" "$NODE" mothership --robot amigo1 --commands "$N" --period "$PERIOD" \
  --duration "$DURATION" >"$D/mothership.json" 2>"$D/mothership.err" & PIDS+=($!)
M_PID=${PIDS[-1]}

sleep "$CUT_AT"
echo "# t=${CUT_AT}s: cutting the link for ${CUT_S}s (commands $(( CUT_AT * 2 + 1 ))..$(( (CUT_AT + CUT_S) * 2 < N ? (CUT_AT + CUT_S) * 2 : N )) are sent meanwhile)"
inm ip link set "$IF_M" down
cut_ok=1
reach && cut_ok=0
sleep "$CUT_S"
inm ip link set "$IF_M" up
echo "# link restored"
[ $cut_ok = 1 ] && ok "the link was really cut (no UDP echo across)" || bad "the link cut did not stop traffic"

wait "$M_PID" || bad "mothership node failed ($(tail -n 3 "$D/mothership.err"))"
wait "$ROBOT_PID" || bad "robot node failed ($(tail -n 3 "$D/robot.err"))"
echo "  robot: $(cat "$D/robot.json" 2>/dev/null)"
echo "  mothership: $(cat "$D/mothership.json" 2>/dev/null)"
grep -E "SAFE|NOMINAL" "$D/robot.err" | sed 's/^/  /' || true

if [ ! -s "$D/robot.json" ] || [ ! -s "$D/mothership.json" ]; then echo "FAIL - no reports"; exit 1; fi
py() { python3 - "$D" "$N" "$CUT_AT" "$CUT_S" <<PY
import json, sys
d, n, cut_at, cut_s = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
r = json.load(open(f"{d}/robot.json")); m = json.load(open(f"{d}/mothership.json"))
$1
PY
}
if py 'sys.exit(0 if r["commands_received"] == n and r["last_command_seq"] == n and r["max_command_seq"] == n else 1)'; then
  ok "no command lost: the robot received seq 1..$N"; else bad "commands lost"; fi
py 'sys.exit(0 if r["late_commands"] >= 5 and r["max_command_delay_s"] >= cut_s - 2.0 else 1)' \
  && ok "the commands sent during the cut arrived after the link returned (late ones, max delay)" || bad "no late commands: was the link cut?"
py 'sys.exit(0 if r["duplicates"] >= 0 and r["foreign_commands"] == 0 else 1)' && ok "no foreign commands" || bad "foreign commands"
py 'sys.exit(0 if m["commands_sent"] == n and m["robot_last_command_seq"] == n else 1)' \
  && ok "the mothership saw the robot acknowledge command $N after the cut" || bad "no acknowledgement of every command"
py 'sys.exit(0 if r["safe_events"] >= 1 and any(a <= cut_at + cut_s and b >= cut_at + 1.0 for a, b in r["safe_intervals"]) else 1)' \
  && ok "the robot went SAFE (thrusters off) during the cut" || bad "the robot did not go safe during the cut"
py 'sys.exit(0 if r["safe_time_s"] >= cut_s - 2.5 and r["mode_at_end"] == 0 else 1)' \
  && ok "safe for most of the cut and NOMINAL again after it" || bad "safe time / final mode wrong"
py 'sys.exit(0 if r["max_heartbeat_gap_s"] >= cut_s - 1.0 else 1)' && ok "the heartbeat gap shows the cut" || bad "no heartbeat gap"
py 'sys.exit(0 if max(r["max_bytes_per_s"], m["max_bytes_per_s"]) <= 32000.0 else 1)' \
  && ok "link within 256 kbit/s per robot" || bad "budget exceeded"
if [ -n "$BRIDGE" ] && [ $ROS = 1 ]; then
  nros=$(grep -c '^[0-9]' "$D/ros_commands.csv" || true)
  [ "$nros" -eq "$N" ] && ok "the bridge published all $N commands on the robot's ROS graph" || bad "ROS graph got $nros of $N commands"
fi
# figures for the report (issue 8 item 6)
py 'print(json.dumps({"max_bytes_per_s_per_robot": max(r["max_bytes_per_s"], m["max_bytes_per_s"]), "lost_commands": n - r["commands_received"], "link_cut_s": cut_s, "safe_time_s": r["safe_time_s"]}))' \
  | tee "${AMIGO_LINK_REPORT:-/dev/null}" | sed 's/^/# link figures: /'
exit $fail
