#!/usr/bin/env bash
# rviz (rviz/amigo.rviz) under Xvfb while `rosbag play --clock` plays a recorded run: rviz stays up, is
# connected to the player on the documented topics (mesh marker, TF and static TF for the robot model,
# planned and flown paths), and draws a scene (screenshot from Xvfb's framebuffer file, not blank, the
# mesh drawn: test/rviz_screenshot_check.py). Script test of the bringup package (ctest amigo_rviz_playback,
# root CMakeLists.txt, under catkin's env.sh). Usage: test/rviz_playback.sh [BUILD_DIR]
# The run: scenarios/bennu_single_hop.yaml through the batch runner -> tools/run2bag.py (test/bag_fixture.sh).
# Needs Debian's rviz, xvfb, libgl1-mesa-dri (./amigo setup). RVIZ_SHOT=FILE.png keeps the screenshot.
# ~30 s on an idle 2-core machine.
BUILD="${1:-}"
# shellcheck source=test/bag_fixture.sh
source "$(dirname "${BASH_SOURCE[0]}")/bag_fixture.sh"
T0="$(date +%s.%N)"
command -v rviz >/dev/null || fail "rviz not installed (./amigo setup installs Debian's rviz)"
command -v Xvfb >/dev/null || fail "Xvfb not installed (./amigo setup installs Debian's xvfb)"
bag_make
master_start
# the robot model: robot_description is a parameter, not a topic (docs/ros_api.md)
python3 "$ROOT/urdf/gen_urdf.py" --prefix amigo_1/ >"$TMP/amigo_1.urdf"
rosparam set -t "$TMP/amigo_1.urdf" /amigo_1/robot_description

# a private X server: Xvfb picks a free display (-displayfd) and keeps its framebuffer in $TMP/fb
mkdir -p "$TMP/fb"
exec 3>"$TMP/display"
Xvfb -displayfd 3 -screen 0 1024x768x24 -fbdir "$TMP/fb" -nolisten tcp >"$TMP/xvfb.log" 2>&1 &
bg $!
exec 3>&-
for _ in $(seq 1 50); do [ -s "$TMP/display" ] && break; sleep 0.1; done
[ -s "$TMP/display" ] || { cat "$TMP/xvfb.log" >&2; fail "Xvfb did not start"; }
export DISPLAY=":$(head -n 1 "$TMP/display")"
export LIBGL_ALWAYS_SOFTWARE=1 XDG_RUNTIME_DIR="$TMP"
rviz -d "$ROOT/rviz/amigo.rviz" >"$TMP/rviz.log" 2>&1 &
RVIZ=$!
bg "$RVIZ"
NODE=""
for _ in $(seq 1 150); do
  NODE="$(rosnode list 2>/dev/null | grep '^/rviz' | head -n 1 || true)"
  [ -n "$NODE" ] && break
  kill -0 "$RVIZ" 2>/dev/null || break
  sleep 0.2
done
[ -n "$NODE" ] || { cat "$TMP/rviz.log" >&2; fail "rviz did not register with the master"; }
check 'true' "rviz up as $NODE after $(elapsed "$T0") s"
sleep 3   # let it draw its first frames (background only: nothing received yet)
python3 "$HERE/rviz_screenshot_check.py" save "$TMP/fb/Xvfb_screen0" "$TMP/before.npy"

bag_play_bg 400
# while it plays: rviz's inbound connections (rosnode info: topic, peer, direction) to the player
sleep 5
rosnode info "$NODE" >"$TMP/node_info.txt" 2>&1 || true
PLAYER="$(rosnode list 2>/dev/null | grep '^/play_' | head -n 1 || true)"
check '[ -n "$PLAYER" ]' "the player node is up ($PLAYER)"
python3 - "$TMP/node_info.txt" "$PLAYER" >"$TMP/conn.txt" <<'EOF'
import re, sys
txt, player = open(sys.argv[1]).read(), sys.argv[2]
conn = txt.split("Connections:", 1)[1] if "Connections:" in txt else ""
for block in re.split(r"\n\s*\* topic: ", "\n" + conn)[1:]:
    topic = block.split("\n", 1)[0].strip()
    if ("to: " + player) in block and "direction: inbound" in block:
        print(topic)
EOF
for t in /asteroid/mesh /tf /tf_static /amigo_1/planned_path /amigo_1/flown_path; do
  check 'grep -qx "$t" "$TMP/conn.txt"' "rviz subscribes $t and is connected to the player"
done
for t in /amigo_2/flown_path /amigo_4/planned_path; do
  rostopic info "$t" >"$TMP/info.txt" 2>&1 || true
  check 'grep -q "$NODE" "$TMP/info.txt"' "rviz subscribes $t (in the config; no robot 2-4 in this bag)"
done
rc=0
wait "$PLAY_PID" || rc=$?
check '[ "$rc" -eq 0 ]' "rosbag play finished ($rc)"
sleep 2
check 'kill -0 "$RVIZ" 2>/dev/null && rosnode ping -c 1 "$NODE" >/dev/null 2>&1' "rviz still up and answering after the playback"
check '! grep -qiE "segmentation|core dumped|terminate called|\[FATAL\]" "$TMP/rviz.log"' "no crash or fatal error in the rviz log"
python3 "$HERE/rviz_screenshot_check.py" compare "$TMP/before.npy" "$TMP/fb/Xvfb_screen0" ${RVIZ_SHOT:+--png "$RVIZ_SHOT"} \
  || NFAIL=$((NFAIL + 1))
echo "rviz_playback: $NPASS passed, $NFAIL failed ($(elapsed "$T0") s)"
[ "$NFAIL" -eq 0 ]
