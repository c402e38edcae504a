#!/usr/bin/env bash
# Script-level check of the hop planner (issue 5 "Done when"): plan hops with `amigo hop`, re-run
# `amigo propagate --stop-on-impact` from each leg's burn-end state, and require the landing within
# 0.25 m of the target. usage: hop_propagate_check.sh [BIN_DIR]   (default: ./amigo's tools)
# BIN_DIR holds amigo_hop and amigo_propagate (e.g. a standalone build's bin/).
set -euo pipefail
bin="${1:-}"
run() { # tool args...
  local t="$1"; shift
  if [ -n "$bin" ]; then "$bin/amigo_$t" "$@"; else "$(dirname "$0")/../../../../amigo" "$t" "$@"; fi
}
check() { # [--len MIN:MAX] body hop-args...   (--len: launch-to-target distance of the single hop, m)
  local len=""
  if [ "$1" = "--len" ]; then len="$2"; shift 2; fi
  local body="$1"; shift
  local plan; plan="$(run hop --shape "$body" "$@")"
  local n; n="$(python3 -c 'import json,sys; print(len(json.loads(sys.argv[1])["legs"]))' "$plan")"
  if [ -n "$len" ]; then
    python3 -c 'import json,sys,math
d=json.loads(sys.argv[1]); lo,hi=map(float,sys.argv[2].split(":")); l=d["legs"]
e=math.dist(l[0]["launch_m"],l[0]["target_m"]) if len(l)==1 else -1
print("%s hop length %.1f m (expected %s)"%(sys.argv[3],e,sys.argv[2])); sys.exit(0 if lo<=e<=hi else 1)' "$plan" "$len" "$body"
  fi
  for ((k = 0; k < n; k++)); do
    local st te
    read -r st te < <(python3 -c 'import json,sys
l=json.loads(sys.argv[1])["legs"][int(sys.argv[2])]
print(",".join("%.17g"%x for x in l["burn_end_position_m"]+l["burn_end_velocity_mps"]), 4*l["tof_s"]+1000)' "$plan" "$k")
    local last; last="$(run propagate --shape "$body" --state "$st" --t-end "$te" --dt-out 100000 --stop-on-impact | tail -1)"
    python3 -c 'import json,sys,math
l=json.loads(sys.argv[1])["legs"][int(sys.argv[2])]; row=[float(x) for x in sys.argv[3].split(",")]
e=math.dist(row[1:4],l["target_m"]); print("%s leg %s: landing %.4g m from the target (plan %.3g m), t %.1f s (plan %.1f s)"%(sys.argv[4],sys.argv[2],e,l["landing_error_m"],row[0],l["tof_s"]))
sys.exit(0 if e<=0.25 else 1)' "$plan" "$k" "$last" "$body"
  done
}
# short (~10 m), medium (~50 m) and long (~150 m) hops on each body (issue 5 "Done when"; points near
# the surface so that their projections are that far apart: 9.9 / 49.8 / 149.5 m on Itokawa,
# 10.0 / 47.3 / 148.6 m on Bennu), then a waypoint route and a high projection
check --len 7:13 itokawa --from -8,0,124 --to 2,0,124
check --len 40:60 itokawa --from -8,0,124 --to 42,0,122
check --len 130:170 itokawa --from -60,0,120 --to 90,0,115
check --len 7:13 bennu --from 140,0.5,187 --to 132,0.5,193
check --len 40:60 bennu --from 140,0.5,187 --to 102,0.5,214
check --len 130:170 bennu --from 150,0,200 --to 20,80,230
check itokawa --from -8,0,200 --to 42,0,200
check itokawa --from -100,0,200 --via -60,10,207 --via -20,0,200 --to 170,0,200
echo "hop_propagate_check: all landings within 0.25 m"
