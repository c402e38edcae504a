#!/usr/bin/env bash
# Command-line checks of amigo_hop (issue 5 item 5): --help exits 0; the JSON has exactly the keys the
# issue lists, in that order (plus "points": the projections it asks to report); a hop that cannot be
# planned (escape guard) gets a clear message and exit 1; bad input gets exit 2.
# usage: hop_cli_check.sh BIN_DIR
set -uo pipefail
bin="${1:?usage: hop_cli_check.sh BIN_DIR}"
H="$bin/amigo_hop"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok: $*"; }
ko() { echo "FAIL: $*"; fail=1; }
expect() {
  local want="$1" pat="$2"; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" -eq "$want" ] && grep -Eq -- "$pat" "$tmp/err" && [ ! -s "$tmp/out" ]; then ok "rc $rc '$pat': ${*:2}"
  else ko "expected rc $want, /$pat/ and no stdout, got rc $rc: ${*:2}"; tail -3 "$tmp/err"; fi
}
"$H" --help >"$tmp/h" 2>&1 && grep -q usage "$tmp/h" && ok "--help" || ko "--help"
body=itokawa_1622
shapes="$(dirname "$0")/../../../amigo_dynamics/data/shapes"
expect 2 "--from needs x,y,z" "$H" --shape $body --from 1,2 --to 0,0,200
expect 2 "--to needs x,y,z" "$H" --shape $body --from 0,0,200 --to 1,2,nan
expect 2 "--from and --to are required" "$H" --shape $body --from 0,0,200
expect 2 "--shape is required" "$H" --from 0,0,200 --to 10,0,200
expect 2 "neither a readable file nor a named body" "$H" --shape no_such_body --from 0,0,200 --to 10,0,200
expect 2 "a shape file needs --gm GM and --period-h P" "$H" --shape "$shapes/itokawa_geodesynets_813v_1622f_km.obj" --from 0,0,200 --to 10,0,200
expect 2 "--tof must be > 0" "$H" --shape $body --from 0,0,200 --to 10,0,200 --tof -5
expect 2 "invalid planner parameter" "$H" --shape $body --from 0,0,200 --to 10,0,200 --cone-deg 120
expect 2 "unknown option" "$H" --shape $body --from 0,0,200 --to 10,0,200 --bogus 1
expect 1 "would escape" "$H" --shape $body --from -20,0,200 --to 20,0,200 --escape-frac 0.01
# the default mass comes from the URDF: an unreadable one is bad input; --mass overrides it (not read then)
expect 2 "cannot read the robot model" "$H" --shape $body --from -20,0,200 --to 20,0,200 --urdf "$tmp/none.urdf"
expect 1 "would escape" "$H" --shape $body --from -20,0,200 --to 20,0,200 --escape-frac 0.01 --urdf "$tmp/none.urdf" --mass 1.06
expect 1 "project onto the same surface point" "$H" --shape $body --from 0,0,200 --to 0,0,200
if "$H" --shape $body --from -20,0,200 --via 0,0,200 --to 20,0,200 >"$tmp/plan.json" 2>"$tmp/err"; then
  python3 - "$tmp/plan.json" <<'PY' && ok "JSON keys as issue 5 item 5" || ko "JSON keys"
import json, sys, math
d = json.load(open(sys.argv[1]))
assert list(d) == ["body", "legs", "total_dv_mps", "total_propellant_kg", "plan_wall_s", "points"], list(d)
assert list(d["body"]) == ["name", "gm_m3s2", "period_h"] and d["body"]["name"] == "itokawa_1622"
keys = ["launch_m", "target_m", "burn_dir", "burn_s", "burn_end_position_m", "burn_end_velocity_mps", "tof_s",
        "landing_m", "landing_error_m", "dv_mps", "propellant_kg"]
assert len(d["legs"]) >= 2
for leg in d["legs"]:
    assert list(leg) == keys, list(leg)
    for k in ("launch_m", "target_m", "burn_dir", "burn_end_position_m", "burn_end_velocity_mps", "landing_m"):
        assert len(leg[k]) == 3 and all(math.isfinite(x) for x in leg[k])
    assert abs(math.hypot(*leg["burn_dir"]) - 1) <= 1e-6
    assert leg["burn_s"] > 0 and leg["tof_s"] > 0 and 0 <= leg["landing_error_m"] <= 0.25
assert abs(d["total_dv_mps"] - sum(l["dv_mps"] for l in d["legs"])) <= 1e-8 * d["total_dv_mps"]
assert abs(d["total_propellant_kg"] - sum(l["propellant_kg"] for l in d["legs"])) <= 1e-8 * d["total_propellant_kg"]
assert len(d["points"]) == 3 and all(list(p) == ["input_m", "projected_m"] for p in d["points"])
assert d["plan_wall_s"] >= 0
PY
else ko "hop plan failed"; cat "$tmp/err"; fi
exit $fail
