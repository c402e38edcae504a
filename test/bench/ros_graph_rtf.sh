#!/usr/bin/env bash
# Benchmark (issue 7 item 5), not a test: the ROS graph's realtime factor with N robots.
#   test/bench/ros_graph_rtf.sh [N ...]          (default: 4 16)
# For each N: a scenario with N robots (the 4 of scenarios/default_swarm.yaml, repeated with start points
# shifted by 3 m per copy; the dynamics projects them onto the surface; same routes), launched with
# launch/swarm.launch scenario:=... (the whole graph: dynamics + 5 nodes per robot + robot_state_publisher),
# requested real_time_factor $RTF (default 200: the dynamics runs as fast as it can up to that), on
# $BODY (default itokawa, the 49152-face mesh). After $WARM s of wall time (startup, plans), /clock is
# sampled, again after $WALL s (default 60): realtime factor = sim time / wall time over that window.
# Needs the catkin workspace built (./amigo build). Prints one line per N.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
RTF="${RTF:-200}" BODY="${BODY:-itokawa}" WALL="${WALL:-60}" WARM="${WARM:-20}"
[ $# -gt 0 ] || set -- 4 16
set +u; source "$ROOT/catkin_ws/devel/setup.bash"; set -u
export ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
tmp="$(mktemp -d)"
cleanup() { for p in ${PIDS:-}; do kill -INT -- "-$p" 2>/dev/null || true; done; sleep 2
            for p in ${PIDS:-}; do kill -- "-$p" 2>/dev/null || true; done; rm -rf "$tmp"; }
trap cleanup EXIT
clock_s() { timeout 10 rostopic echo -n 1 /clock 2>/dev/null | awk '/secs:/{if(!s){s=$2}else{n=$2}} END{printf "%.3f\n", s+n*1e-9}'; }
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
  setsid roscore -p "$port" >"$tmp/core_$n.log" 2>&1 & PIDS="${PIDS:-} $!"
  sleep 3
  setsid roslaunch amigo swarm.launch scenario:="$scen" scenario_body:="$BODY" real_time_factor:="$RTF" \
    scenario_launch:="$tmp/gen_$n.launch" >"$tmp/launch_$n.log" 2>&1 & PIDS="$PIDS $!"
  sleep "$WARM"
  s0="$(clock_s)"; w0="$(date +%s.%N)"
  sleep "$WALL"
  s1="$(clock_s)"; w1="$(date +%s.%N)"
  load="$(cut -d' ' -f1 /proc/loadavg)"
  /usr/bin/python3 -c "import sys; s0,s1,w0,w1=map(float,sys.argv[1:5]); print('%-8s %-10.1f %-10.1f %-10.1f %-8s' % (sys.argv[5], s1-s0, w1-w0, (s1-s0)/(w1-w0), sys.argv[6]))" \
    "$s0" "$s1" "$w0" "$w1" "$n" "$load"
  for p in $PIDS; do kill -INT -- "-$p" 2>/dev/null || true; done
  sleep 4
  for p in $PIDS; do kill -- "-$p" 2>/dev/null || true; done
  PIDS=""
done
