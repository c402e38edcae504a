# Shared set-up of the bag playback script tests (sourced, not run): test/rviz_playback.sh,
# test/bag_listener.sh, test/bag_topics.sh. Provides
#   ROOT, TMP (removed on exit), SCEN (scenarios/bennu_single_hop.yaml), RUN ($TMP/run: a batch run of
#   SCEN and its run.bag from tools/run2bag.py), bag_make, master_start (a private roscore on a free
#   port, /use_sim_time true), bag_play / bag_play_bg RATE, bg PID (kill PID on exit), fail MSG,
#   check OK_EXPR MSG (counts). amigo_sim: $AMIGO_SIM, else BUILD_DIR/bin, else the repo's builds.
# Usage in a test: BUILD=${1:-}; source "$(dirname "$0")/bag_fixture.sh"; bag_make; master_start
# The bag is made here each time in the test's own temporary directory (no file of another run is used).
set -euo pipefail
HERE="$(cd "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")" && pwd)"   # the repo's test/ (through symlinks)
ROOT="$(cd "$HERE/.." && pwd -P)"
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"   # Debian's python3 (rospy, rosbag, catkin_pkg)
export ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
BUILD="${BUILD:-$ROOT/catkin_ws/build}"
SCEN="$ROOT/scenarios/bennu_single_hop.yaml"
TMP="$(mktemp -d /tmp/amigo_bagtest.XXXXXX)"
RUN="$TMP/run"
_BG_PIDS=()
NPASS=0
NFAIL=0
_cleanup() {
  local p
  for p in "${_BG_PIDS[@]:-}"; do
    [ -n "$p" ] || continue
    kill "$p" 2>/dev/null || true
  done
  for p in "${_BG_PIDS[@]:-}"; do
    [ -n "$p" ] || continue
    for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$p" 2>/dev/null || true
  done
  rm -rf "$TMP"
}
trap _cleanup EXIT
bg() { _BG_PIDS+=("$1"); }
fail() { echo "$(basename "$0"): $*" >&2; exit 1; }
check() { # check "shell condition" "what"
  if eval "$1"; then NPASS=$((NPASS + 1)); echo "ok   $2"; else NFAIL=$((NFAIL + 1)); echo "FAIL $2"; fi
}
elapsed() { python3 -c "import time,sys; print('%.1f' % (time.time() - float(sys.argv[1])))" "$1"; }

bag_make() {
  local sim="" p
  for p in "${AMIGO_SIM:-}" "$BUILD/bin/amigo_sim" "$BUILD"/../devel/lib/amigo_*/amigo_sim "$ROOT/catkin_ws/build/bin/amigo_sim" "$ROOT/build/mission/bin/amigo_sim"; do
    [ -x "$p" ] && { sim="$p"; break; }
  done
  [ -n "$sim" ] || fail "amigo_sim not found (build dir $BUILD)"
  "$sim" "$SCEN" --t-max 8000 --out "$RUN" --progress 0 >"$TMP/sim.log" 2>&1 || { cat "$TMP/sim.log" >&2; fail "amigo_sim failed"; }
  python3 "$ROOT/tools/run2bag.py" "$RUN" --scenario "$SCEN" >/dev/null || fail "run2bag.py failed"
}

master_start() {
  local port
  port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()')"
  export ROS_MASTER_URI="http://127.0.0.1:$port"
  roscore -p "$port" >"$TMP/roscore.log" 2>&1 &
  bg $!
  for _ in $(seq 1 100); do
    rosparam set /use_sim_time true 2>/dev/null && return 0
    sleep 0.2
  done
  cat "$TMP/roscore.log" >&2
  fail "roscore on port $port did not come up"
}

# rosbag play of the test bag: fast (-r RATE), its /clock, 2 s after advertising for subscribers to connect
# (and a large publisher queue: a fast replay must not drop messages)
bag_play() { # bag_play RATE [extra rosbag play args]: in the foreground
  local rate="$1"; shift
  rosbag play --clock -d 2 --queue 10000 -r "$rate" -q "$@" "$RUN/run.bag" >"$TMP/play.log" 2>&1
}
bag_play_bg() { # bag_play_bg RATE [extra args]: in the background, its pid in PLAY_PID (killed on exit)
  local rate="$1"; shift
  rosbag play --clock -d 2 --queue 10000 -r "$rate" -q "$@" "$RUN/run.bag" >"$TMP/play.log" 2>&1 &
  PLAY_PID=$!
  bg "$PLAY_PID"
}

