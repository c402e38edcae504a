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
check() { # body hop-args...
  local body="$1"; shift
  local plan; plan="$(run hop --shape "$body" "$@")"
  local n; n="$(python3 -c 'import json,sys; print(len(json.loads(sys.argv[1])["legs"]))' "$plan")"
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
check itokawa --from -8,0,200 --to 42,0,200
check itokawa --from -100,0,200 --via -60,10,207 --via -20,0,200 --to 170,0,200
check bennu --from 150,0,200 --to 20,80,230
echo "hop_propagate_check: all landings within 0.25 m"
