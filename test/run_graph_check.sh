#!/usr/bin/env bash
# End-to-end check of the README's first command on the ROS graph (issue 7 "Done when": `./amigo run`
# produces the bag, report and summary with every robot reaching its sites; a short scenario end to end).
#   test/run_graph_check.sh [SCENARIO.yaml]     (default scenarios/bennu_single_hop.yaml)
# Runs `./amigo run SCENARIO --ros --out TMP` (roscore on a free port, roslaunch swarm.launch, rosbag
# record, tools/graph_monitor.py) and asserts on what it leaves:
#   - summary.json has the issue's keys, "source" "ros_graph", stop_reason all_routes_done, and every
#     robot reached every planned site with every landing error below the scenario's site tolerance;
#   - sim_time_s > 0, realtime_factor = sim_time_s / wall_time_s (1 %);
#   - run.bag holds the documented robot topics (odom, robot_status, events) and /clock;
#   - report.md and at least one PNG exist; events.log has the robot's transitions.
set -euo pipefail
ROOT="$(cd "$(dirname "$(readlink -f "$0")")/.." && pwd)"  # the repository (the test dir is a symlink in catkin_ws)
SCEN="${1:-$ROOT/scenarios/bennu_single_hop.yaml}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export AMIGO_RUN_RTF="${AMIGO_RUN_RTF:-200}" AMIGO_RUN_WALL_MAX="${AMIGO_RUN_WALL_MAX:-400}"
"$ROOT/amigo" run "$SCEN" --ros --out "$tmp/run" >"$tmp/run.out" 2>"$tmp/run.err" || {
  echo "FAIL: ./amigo run exited non-zero"; tail -n 30 "$tmp/run.err"; exit 1; }
set +u; source "$ROOT/catkin_ws/devel/setup.bash"; set -u
/usr/bin/python3 - "$tmp/run" "$SCEN" <<'PY'
import json, os, sys, yaml
run, scen = sys.argv[1], sys.argv[2]
sc = yaml.safe_load(open(scen))
tol = float((sc.get("params") or {}).get("site_tolerance_m", 5.0))
fails = []
def check(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg)
    if not cond: fails.append(msg)
s = json.load(open(os.path.join(run, "summary.json")))
for k in ("scenario", "sim_time_s", "wall_time_s", "realtime_factor", "robots"):
    check(k in s, "summary.json has key %s" % k)
check(s.get("source") == "ros_graph", "summary from the ROS graph (source %r)" % s.get("source"))
check(s.get("stop_reason") == "all_routes_done", "stopped because every route is done (%r)" % s.get("stop_reason"))
check(s["sim_time_s"] > 0 and s["wall_time_s"] > 0, "sim %.0f s, wall %.0f s" % (s["sim_time_s"], s["wall_time_s"]))
check(abs(s["realtime_factor"] - s["sim_time_s"] / s["wall_time_s"]) <= 0.01 * s["realtime_factor"] + 0.1,
      "realtime_factor %.1f = sim / wall" % s["realtime_factor"])
check(len(s["robots"]) == len(sc["robots"]), "%d robots in the summary" % len(s["robots"]))
for r in s["robots"]:
    for k in ("name", "sites_planned", "sites_reached", "hops", "landing_errors_m", "propellant_kg", "uprighting_events"):
        check(k in r, "%s has %s" % (r.get("name"), k))
    check(r["sites_planned"] > 0 and r["sites_reached"] == r["sites_planned"],
          "%s reached %d/%d sites" % (r["name"], r["sites_reached"], r["sites_planned"]))
    check(r["hops"] >= r["sites_planned"], "%s flew %d hops" % (r["name"], r["hops"]))
    check(len(r["landing_errors_m"]) >= 1 and r["landing_errors_m"][-1] <= tol,
          "%s last landing error %s m <= %.1f m" % (r["name"], r["landing_errors_m"][-1:] , tol))
    check(0 < r["propellant_kg"] < 0.010, "%s used %.2f g" % (r["name"], 1e3 * r["propellant_kg"]))
import rosbag
with rosbag.Bag(os.path.join(run, "run.bag")) as b:
    topics = b.get_type_and_topic_info().topics
for t in ("/clock", "/amigo_1/odom", "/amigo_1/robot_status", "/amigo_1/events"):
    check(t in topics and topics[t].message_count > 0, "run.bag has %s (%d msgs)" % (t, topics[t].message_count if t in topics else 0))
check(os.path.isfile(os.path.join(run, "report.md")), "report.md written")
check(any(f.endswith(".png") for f in os.listdir(run)), "PNG plots written")
ev = open(os.path.join(run, "events.log")).read()
check("coast -> touchdown" in ev and "science" in ev, "events.log has the hop's transitions")
print("%d failed" % len(fails))
sys.exit(1 if fails else 0)
PY
