#!/usr/bin/python3
"""Compares three run directories of one run: RUN (the batch runner's own summary.json), A (tools/report.py
--from-bag on RUN/run.bag) and B (tools/bag_listener.py during `rosbag play` of the same bag).
Usage: test/bag_listener_check.py RUN A B    (prints one line per check, exit 1 on a failure)

References and tolerances:
- B against A: the same messages through the same code (tools/bag_run.py), so the figures must be equal:
  counts exactly, landing errors and propellant to 1e-9 (they are computed from identical floats; the
  bound only absorbs the JSON round trip, which is exact for these values anyway). Every message of the
  used topics must have arrived (counts = the bag's: a replay that drops a transition fails here).
- A against RUN (the batch runner's summary.json, an independent computation in mission.c): robots, hops,
  sites, up-righting events exactly; landing errors |d| <= 0.0092 m = the aim point's print precision in
  events.log (0.01 m per coordinate: <= sqrt(3) * 0.005 = 0.0087 m) + summary.json's own rounding
  (0.0005 m); propellant |d| <= 5e-8 kg (summary.json prints %.7f kg).
- The report table (report.md rows of the robots) of B = that of A.
"""
import json
import math
import os
import sys

import rosbag

run, da, db = sys.argv[1:4]
npass, nfail = 0, 0


def check(ok, what):
    global npass, nfail
    if ok:
        npass += 1
        print("ok   %s" % what)
    else:
        nfail += 1
        print("FAIL %s" % what)


ref = json.load(open(os.path.join(run, "summary.json")))
A = json.load(open(os.path.join(da, "summary.json")))
B = json.load(open(os.path.join(db, "summary.json")))
check(A.get("source") == "rosbag" and B.get("source") == "rosbag", "A and B are rebuilt from the bag")
check(A.get("landing_point") == "surface" and B.get("landing_point") == "surface",
      "the mesh arrived in both (landing errors from the surface point)")

# nothing dropped by the live replay
with rosbag.Bag(os.path.join(run, "run.bag")) as bag:
    info = bag.get_type_and_topic_info().topics
used = ["/asteroid/mesh", "/amigo_1/odom", "/amigo_1/robot_status", "/amigo_1/hop_plan"]
for t in used:
    n = info[t].message_count if t in info else 0
    check(n > 0 and B["messages"].get(t) == n and A["messages"].get(t) == n,
          "%s: %s received live, %s read, %d in the bag" % (t, B["messages"].get(t), A["messages"].get(t), n))

check(len(A["robots"]) == len(B["robots"]) == len(ref["robots"]) == 1,
      "robot count A %d, B %d, batch %d" % (len(A["robots"]), len(B["robots"]), len(ref["robots"])))
for ra, rb, rr in zip(A["robots"], B["robots"], ref["robots"]):
    nm = rr["name"]
    check(ra["name"] == rb["name"] == nm, "robot name %s / %s / %s" % (ra["name"], rb["name"], nm))
    for k in ("hops", "sites_planned", "sites_reached", "uprighting_events"):
        check(ra[k] == rb[k] == rr[k], "%s %s: A %s, B %s, batch %s" % (nm, k, ra[k], rb[k], rr[k]))
    ea, eb, er = ra["landing_errors_m"], rb["landing_errors_m"], rr["landing_errors_m"]
    check(len(ea) == len(eb) == len(er) >= 1, "%s landings: A %d, B %d, batch %d" % (nm, len(ea), len(eb), len(er)))
    check(all(abs(x - y) <= 1e-9 for x, y in zip(ea, eb)), "%s landing errors B = A: %s / %s" % (nm, eb, ea))
    dm = max((abs(x - y) for x, y in zip(ea, er)), default=math.inf)
    check(dm <= 0.0092, "%s landing errors A vs batch %s / %s: max |d| %.4f <= 0.0092 m" % (nm, ea, er, dm))
    check(abs(ra["propellant_kg"] - rb["propellant_kg"]) <= 1e-12, "%s propellant B = A" % nm)
    dp = abs(ra["propellant_kg"] - rr["propellant_kg"])
    check(dp <= 5e-8, "%s propellant A %.7f vs batch %.7f kg" % (nm, ra["propellant_kg"], rr["propellant_kg"]))
check(abs(A["sim_time_s"] - B["sim_time_s"]) <= 1e-9 and abs(A["sim_time_s"] - ref["sim_time_s"]) <= 0.5,
      "sim time A %.1f, B %.1f, batch %.1f s (the last CSV row is <= 0.5 s before the end)" % (
          A["sim_time_s"], B["sim_time_s"], ref["sim_time_s"]))


def table(d):
    rows = [x for x in open(os.path.join(d, "report.md")).read().splitlines() if x.startswith("| ") and "---" not in x]
    return rows[1:]


ta, tb = table(da), table(db)
check(len(ta) == 1 and ta == tb, "report.md robot table of B = A: %s" % tb)
for fn in ("trajectories.png", "trajectories_local.png", "propellant.png", "landing_errors.png"):
    check(os.path.getsize(os.path.join(db, fn)) > 10000, "B/%s written" % fn)
print("bag_listener_check: %d passed, %d failed" % (npass, nfail))
sys.exit(1 if nfail else 0)
