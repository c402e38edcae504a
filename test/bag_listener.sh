#!/usr/bin/env bash
# Report from a live `rosbag play` (tools/bag_listener.py) = report from the bag file (tools/report.py
# --from-bag) = the batch runner's own summary.json. Script test of the bringup package (ctest
# amigo_bag_listener, root CMakeLists.txt, under catkin's env.sh). Usage: test/bag_listener.sh [BUILD_DIR]
# A bennu_single_hop batch run -> tools/run2bag.py -> run.bag, then
#   A: tools/report.py --from-bag run.bag --out A          (rosbag Python API)
#   B: tools/bag_listener.py --out B while `rosbag play --clock -k -r 300` plays run.bag on a private master
#   checks (test/bag_listener_check.py): the figures of A and B equal, both against the batch summary,
#   nothing dropped by the replay, the report table of B = that of A; error paths of the listener.
# ~20 s on an idle 2-core machine (the replay of 4216 s sim at 300x is 14 s of it).
BUILD="${1:-}"
# shellcheck source=test/bag_fixture.sh
source "$(dirname "${BASH_SOURCE[0]}")/bag_fixture.sh"
T0="$(date +%s.%N)"
bag_make
SUM0="$(md5sum "$RUN/summary.json" "$RUN/amigo1.csv" "$RUN/routes.json")"
python3 "$ROOT/tools/report.py" --from-bag "$RUN/run.bag" --out "$TMP/A" --scenario "$SCEN" >/dev/null \
  || fail "report.py --from-bag failed"
master_start
python3 "$ROOT/tools/bag_listener.py" --out "$TMP/B" --scenario "$SCEN" --robots 1 --idle-s 3 --timeout-s 60 \
  >"$TMP/listener.out" 2>"$TMP/listener.err" &
LPID=$!
bg "$LPID"
for _ in $(seq 1 150); do grep -q "listening" "$TMP/listener.err" && break; sleep 0.1; done
grep -q "listening" "$TMP/listener.err" || { cat "$TMP/listener.err" >&2; fail "bag_listener.py did not start"; }
# -k: the player stays up after the last message (it exits right after publishing it otherwise, and the
# messages still in its queue, e.g. the final robot_status, can be lost); the listener ends on its idle time
bag_play_bg 300 -k
rc=0
wait "$LPID" || rc=$?
kill -0 "$PLAY_PID" 2>/dev/null || fail "rosbag play -k ended early: $(cat "$TMP/play.log")"
kill -INT "$PLAY_PID" 2>/dev/null || true
[ "$rc" -eq 0 ] || { cat "$TMP/listener.err" >&2; fail "bag_listener.py exited $rc"; }
grep -q "$TMP/B" "$TMP/listener.out" || fail "bag_listener.py did not print its directory"

# error paths: nothing playing -> clear message, exit 2; a batch run directory is not overwritten
rc=0
python3 "$ROOT/tools/bag_listener.py" --out "$TMP/C" --robots 1 --timeout-s 1 2>"$TMP/err1.txt" >/dev/null || rc=$?
check '[ "$rc" -eq 2 ] && grep -q "no robot topic received" "$TMP/err1.txt"' "listener without a playback: exit 2 and a clear message ($rc)"
rc=0
python3 "$ROOT/tools/bag_listener.py" --out "$RUN" --robots 1 --timeout-s 1 2>"$TMP/err2.txt" >/dev/null || rc=$?
check '[ "$rc" -eq 2 ] && grep -q "already holds a run" "$TMP/err2.txt"' "listener refuses a batch run directory ($rc)"
rc=0
python3 "$ROOT/tools/report.py" --from-bag "$RUN/run.bag" --out "$RUN" 2>"$TMP/err3.txt" >/dev/null || rc=$?
check '[ "$rc" -ne 0 ] && grep -q "already holds a run" "$TMP/err3.txt"' "report.py --from-bag refuses a batch run directory"
check '[ "$(md5sum "$RUN/summary.json" "$RUN/amigo1.csv" "$RUN/routes.json")" = "$SUM0" ]' "batch run directory untouched"

python3 "$HERE/bag_listener_check.py" "$RUN" "$TMP/A" "$TMP/B" || NFAIL=$((NFAIL + 1))
echo "bag_listener: shell checks $NPASS passed, $NFAIL failed ($(elapsed "$T0") s)"
[ "$NFAIL" -eq 0 ]
