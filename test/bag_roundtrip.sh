#!/usr/bin/env bash
# Round trip batch run -> tools/run2bag.py -> rosbag python API (script test of the bringup package,
# registered with ctest in the root CMakeLists.txt; run under catkin's env.sh so that rosbag and the
# generated amigo_msgs module import). Usage: test/bag_roundtrip.sh [BUILD_DIR]
# Reference: the batch runner's own CSV (the bag must carry its rows bit-for-bit: float64 round trip of
# the printed values, hence the 1e-9 m tolerance) and its mode column (every change = one robot_status).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd -P)"
BUILD="${1:-$ROOT/catkin_ws/build}"
SIM=""
for p in "$BUILD/bin/amigo_sim" "$BUILD"/../devel/lib/amigo_*/amigo_sim "$ROOT/catkin_ws/build/bin/amigo_sim" "$ROOT/build/mission/bin/amigo_sim"; do
  [ -x "$p" ] && { SIM="$p"; break; }
done
[ -n "$SIM" ] || { echo "bag_roundtrip: amigo_sim not found (build dir $BUILD)" >&2; exit 1; }
TMP="$(mktemp -d /tmp/amigo_bag_roundtrip.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
SCEN="$ROOT/scenarios/bennu_single_hop.yaml"
"$SIM" "$SCEN" --t-max 8000 --out "$TMP" --progress 0 >/dev/null
/usr/bin/python3 "$ROOT/tools/run2bag.py" "$TMP" --scenario "$SCEN" >/dev/null
# a bad directory is a clear error with a non-zero exit
if /usr/bin/python3 "$ROOT/tools/run2bag.py" "$TMP/nonexistent" --scenario "$SCEN" 2>"$TMP/err.txt"; then
  echo "bag_roundtrip: run2bag.py accepted a missing directory" >&2; exit 1
fi
grep -q "no routes.json" "$TMP/err.txt" || { echo "bag_roundtrip: unclear error: $(cat "$TMP/err.txt")" >&2; exit 1; }
/usr/bin/python3 "$HERE/bag_roundtrip_check.py" "$TMP" "$SCEN"
