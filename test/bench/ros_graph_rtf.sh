#!/usr/bin/env bash
# Benchmark (issue 7 item 5), not a test: the ROS graph's realtime factor with N robots.
#   test/bench/ros_graph_rtf.sh [N ...]          (default: 4 16)
# For each N: a scenario with N robots (the 4 of scenarios/default_swarm.yaml, repeated with start points
# shifted by 3 m per copy; the dynamics projects them onto the surface; same routes), launched with
# launch/swarm.launch scenario:=... (the whole graph: dynamics + 5 nodes per robot + robot_state_publisher),
# requested real_time_factor $RTF (default 200: the dynamics runs as fast as it can up to that), on
# $BODY (default itokawa, the 49152-face mesh). After $WARM s of wall time (startup, plans), /clock is
# sampled, again after $WALL s (default 60): realtime factor = sim time / wall time over that window.
# Needs the catkin workspace built (./amigo build; WS=/path/to/ws selects another workspace's devel/).
# TOP=FILE appends a per-process CPU snapshot (top -b, 5 s average) taken inside each window to FILE.
# Prints one line per N.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
RTF="${RTF:-200}" BODY="${BODY:-itokawa}" WALL="${WALL:-60}" WARM="${WARM:-20}"
[ $# -gt 0 ] || set -- 4 16
set +u; source "${WS:-$ROOT/catkin_ws}/devel/setup.bash"; set -u
export ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
tmp="$(mktemp -d)"
# stop one run: roslaunch first (SIGINT; it stops its nodes, each in its own session, while the master is
# still up; without the master a node hangs in its shutdown), then what is left of this run (processes with
# its ROS_MASTER_URI: the nodes roslaunch did not stop), then the master
stop_run() {
  [ -n "${LPID:-}" ] && kill -INT -- "-$LPID" 2>/dev/null || true
  if [ -n "${LPID:-}" ]; then for _ in $(seq 60); do kill -0 "$LPID" 2>/dev/null || break; sleep 1; done; fi
  [ -n "${LPID:-}" ] && kill -- "-$LPID" 2>/dev/null || true
  local d p
  for d in /proc/[0-9]*; do
    p="${d#/proc/}"
    [ "$p" = "$$" ] || [ "$p" = "${CPID:-}" ] && continue
    { tr '\0' '\n' <"$d/environ"; } 2>/dev/null | grep -qx "ROS_MASTER_URI=${ROS_MASTER_URI:-none}" && kill "$p" 2>/dev/null || true
  done
  [ -n "${CPID:-}" ] && kill -INT -- "-$CPID" 2>/dev/null || true
  sleep 2
  [ -n "${CPID:-}" ] && kill -- "-$CPID" 2>/dev/null || true
  LPID="" CPID=""
  return 0
}
cleanup() { stop_run; rm -rf "$tmp"; }
trap cleanup EXIT
# one /clock sample as "wall_s sim_s" (wall time taken when the message arrived; rospy, not rostopic: under
# load rostopic's startup took > 10 s at 16 robots); "nan nan" when none arrived within 60 s
clock_s() {
  timeout 60 /usr/bin/python3 -c '
import time, rospy
from rosgraph_msgs.msg import Clock
rospy.init_node("rtf_probe", anonymous=True, disable_signals=True)
m = rospy.wait_for_message("/clock", Clock, timeout=50)
print("%.6f %.6f" % (time.time(), m.clock.to_sec()))' 2>/dev/null || echo "nan nan"
}
printf '%-8s %-10s %-10s %-10s %-8s %s\n' robots sim_s wall_s rtf load1 "(requested $RTF x, body $BODY, window ${WALL} s)"
for n in "$@"; do
  scen="$tmp/bench_$n.yaml"
  /usr/bin/python3 - "$ROOT/scenarios/default_swarm.yaml" "$scen" "$n" <<'PY'
import sys, yaml
src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
sc = yaml.safe_load(open(src))
base = sc["robots"]
robots = []
for i in range(n):
    r = dict(base[i % len(base)])
    k = i // len(base)
    r["name"] = "amigo%d" % (i + 1)
    r["start_m"] = [r["start_m"][0] + 3.0 * k, r["start_m"][1] + 3.0 * k, r["start_m"][2]]
    robots.append(r)
sc["robots"] = robots
sc["scenario"] = "bench_%d" % n
yaml.safe_dump(sc, open(dst, "w"))
PY
  port="$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')"
  export ROS_MASTER_URI="http://127.0.0.1:$port"
  setsid roscore -p "$port" >"$tmp/core_$n.log" 2>&1 & CPID=$!
  sleep 3
  setsid roslaunch amigo swarm.launch scenario:="$scen" scenario_body:="$BODY" real_time_factor:="$RTF" \
    scenario_launch:="$tmp/gen_$n.launch" >"$tmp/launch_$n.log" 2>&1 & LPID=$!
  sleep "$WARM"
  read -r w0 s0 < <(clock_s)
  if [ -n "${TOP:-}" ]; then
    sleep "$(( WALL / 2 ))"
    { echo "== $n robots (requested $RTF x), top -b -d 5 (2nd sample), $(date -u +%FT%TZ)"
      top -b -d 5 -n 2 -w 200 | awk '/^top -/{k++} k==2' | head -40 || true; } >>"$TOP"
    sleep "$(( WALL - WALL / 2 - 5 ))"
  else
    sleep "$WALL"
  fi
  read -r w1 s1 < <(clock_s)
  load="$(cut -d' ' -f1 /proc/loadavg)"
  /usr/bin/python3 -c "import sys; s0,s1,w0,w1=map(float,sys.argv[1:5]); print('%-8s %-10.1f %-10.1f %-10.1f %-8s' % (sys.argv[5], s1-s0, w1-w0, (s1-s0)/(w1-w0), sys.argv[6]))" \
    "$s0" "$s1" "$w0" "$w1" "$n" "$load"
  stop_run
done
