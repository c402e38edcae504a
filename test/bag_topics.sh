#!/usr/bin/env bash
# `rostopic echo -n 1` and `rostopic hz` see the topics docs/ros_api.md documents for a run's bag while
# `rosbag play --clock` plays one, and the docs' tables match the bag (test/bag_topics_check.py). Script
# test of the bringup package (ctest amigo_bag_topics, root CMakeLists.txt, under catkin's env.sh).
# Usage: test/bag_topics.sh [BUILD_DIR]. The run: scenarios/bennu_single_hop.yaml through the batch runner
# -> tools/run2bag.py (test/bag_fixture.sh). ~40 s on an idle 2-core machine (the replay of 4216 s sim at 200x is 21 s of it).
BUILD="${1:-}"
# shellcheck source=test/bag_fixture.sh
source "$(dirname "${BASH_SOURCE[0]}")/bag_fixture.sh"
T0="$(date +%s.%N)"
DOC="$ROOT/docs/ros_api.md"
bag_make
python3 "$HERE/bag_topics_check.py" docs "$DOC" "$RUN/run.bag" || NFAIL=$((NFAIL + 1))
[ -s "$RUN/topic_plan.txt" ] || fail "no topic plan written"
master_start
mkdir -p "$TMP/live"
n=0
declare -a TOPIC_PIDS=() HZ_PIDS=()
# rostopic echo and hz both wait for the topic's type on the master before they subscribe, so they
# subscribe once the player advertises; `rosbag play -d 2` gives them 2 s for that before the first
# message (a latched topic would still deliver its message later; a periodic one the next).
while read -r topic lo hi; do
  rostopic echo -n 1 --noarr "$topic" >"$TMP/live/echo_$n.txt" 2>&1 &
  TOPIC_PIDS+=($!); bg $!
  if [ "$lo" != "-" ]; then
    rostopic hz "$topic" >"$TMP/live/hz_$n.txt" 2>&1 &
    HZ_PIDS+=($!); bg $!
  fi
  n=$((n + 1))
done <"$RUN/topic_plan.txt"
sleep 2   # python start-up of the rostopic processes
alive=0
for p in "${TOPIC_PIDS[@]}" "${HZ_PIDS[@]}"; do kill -0 "$p" 2>/dev/null && alive=$((alive + 1)); done
check '[ "$alive" -eq $(( ${#TOPIC_PIDS[@]} + ${#HZ_PIDS[@]} )) ] && [ "${#HZ_PIDS[@]}" -ge 2 ]' \
  "$alive rostopic processes waiting for the playback (${#TOPIC_PIDS[@]} echo, ${#HZ_PIDS[@]} hz) after $(elapsed "$T0") s"
bag_play 200 --hz 1000 || { cat "$TMP/play.log" >&2; fail "rosbag play failed"; }
# the echo processes end after their message; the hz ones print every second: give them one more print
for p in "${TOPIC_PIDS[@]}"; do
  for _ in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
done
sleep 1.5
for p in "${HZ_PIDS[@]}"; do kill -INT "$p" 2>/dev/null || true; done
python3 "$HERE/bag_topics_check.py" live "$DOC" "$RUN/run.bag" "$TMP/live" || NFAIL=$((NFAIL + 1))
echo "bag_topics: shell checks $NPASS passed, $NFAIL failed ($(elapsed "$T0") s)"
[ "$NFAIL" -eq 0 ]
