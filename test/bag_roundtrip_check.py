#!/usr/bin/python3
"""Checks DIR/run.bag (tools/run2bag.py) against DIR/amigo1.csv of the batch run it came from.

Reference: the CSV itself (positions bit-for-bit after the float64 text round trip: 1e-9 m absolute is
far above that rounding and far below any real change), its mode column (robot_status = first row +
every change, in order, with the same stamps), the spin closed form (rotation angle 2 pi t / P about +z),
and the OBJ face count (mesh points = 3 faces). Prints one line per passed check; exit 1 on a failure.
"""
import csv
import json
import math
import os
import re
import sys

import rosbag

d, scen = sys.argv[1], sys.argv[2]
fails = []
npass = 0


def check(ok, what):
    global npass
    if ok:
        npass += 1
        print("ok   %s" % what)
    else:
        fails.append(what)
        print("FAIL %s" % what)


rows = list(csv.DictReader(open(os.path.join(d, "amigo1.csv"))))
period = float(re.search(r"period_s:\s*([0-9.eE+-]+)", open(scen).read()).group(1))
routes = json.load(open(os.path.join(d, "routes.json")))
scale = 1000.0 if routes.get("units") == "km" else 1.0
n_faces = sum(1 for line in open(routes["shape"]) if line.startswith("f "))

want = {"/clock": "rosgraph_msgs/Clock", "/tf": "tf2_msgs/TFMessage", "/asteroid/mesh": "visualization_msgs/Marker",
        "/amigo_1/odom": "nav_msgs/Odometry", "/amigo_1/robot_status": "amigo_msgs/RobotStatus",
        "/amigo_1/flown_path": "nav_msgs/Path"}
with rosbag.Bag(os.path.join(d, "run.bag")) as bag:
    info = bag.get_type_and_topic_info().topics
    for t, ty in want.items():
        check(t in info and info[t].msg_type == ty, "topic %s of type %s" % (t, ty))
    odom = [(m, t) for _, m, t in bag.read_messages(topics=["/amigo_1/odom"])]
    status = [m for _, m, _ in bag.read_messages(topics=["/amigo_1/robot_status"])]
    clock = [m.clock.to_sec() for _, m, _ in bag.read_messages(topics=["/clock"])]
    tfs = [m for _, m, _ in bag.read_messages(topics=["/tf"])]
    mesh = [m for _, m, _ in bag.read_messages(topics=["/asteroid/mesh"])]
    conns = {}
    rec_min = None
    for topic, _, rt, h in bag.read_messages(return_connection_header=True):
        rec_min = rt if rec_min is None or rt < rec_min else rec_min
        if topic not in conns:
            conns[topic] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in h.items()}

# odom: count, monotonic stamps = bag time, frames, final position
st = [m.header.stamp.to_sec() for m, _ in odom]
check(len(odom) >= 100, "odom count %d >= 100" % len(odom))
check(all(b > a for a, b in zip(st, st[1:])), "odom stamps strictly increasing")
# record times >= ros::TIME_MIN (1 ns): C++ rosbag play skips earlier index entries, so t = 0 is stored at 1 ns
check(rec_min is not None and rec_min.secs * 10**9 + rec_min.nsecs >= 1, "every record time >= 1 ns (rosbag play skips 0)")
check(all(abs(m.header.stamp.to_nsec() - max(t.to_nsec(), 0)) <= (1 if m.header.stamp.to_nsec() == 0 else 0) for m, t in odom),
      "odom stamp = bag time (sim time; t = 0 recorded at 1 ns)")
dts = [b - a for a, b in zip(st, st[1:])]
check(min(dts) >= 0.5 - 1e-6, "odom at most 2 Hz sim (min spacing %.3f s)" % min(dts))
check(all(m.header.frame_id == "asteroid_fixed" and m.child_frame_id == "amigo_1/base_link" for m, _ in odom),
      "odom frames asteroid_fixed -> amigo_1/base_link")
last, p = rows[-1], odom[-1][0].pose.pose.position
err = max(abs(p.x - float(last["x_m"])), abs(p.y - float(last["y_m"])), abs(p.z - float(last["z_m"])))
check(err <= 1e-9 and abs(st[-1] - float(last["t_s"])) <= 1e-9, "final odom = CSV last row (%.2e m)" % err)
check(conns["/amigo_1/odom"].get("amigo_scenario_robot") == "amigo1", "scenario robot name in the connection header")

# robot_status: first row + every mode change, same stamps and order
ref = [(float(r["t_s"]), r["mode"]) for i, r in enumerate(rows) if i == 0 or r["mode"] != rows[i - 1]["mode"]]
got = [(m.header.stamp.to_sec(), m.mode_name) for m in status]
check(len(ref) > 3 and len(got) == len(ref) and all(abs(a[0] - b[0]) < 1e-9 and a[1] == b[1] for a, b in zip(got, ref)),
      "robot_status transitions = CSV mode changes (%d vs %d)" % (len(got), len(ref)))
check(all(s.previous_mode == status[i - 1].mode for i, s in enumerate(status) if i > 0), "previous_mode chains")
check(conns["/amigo_1/robot_status"].get("latching") == "1", "robot_status latched")

# clock and tf
check(len(clock) > 0 and all(b > a for a, b in zip(clock, clock[1:])), "clock strictly increasing")
spin_err = 0.0
frames = set()
for m in tfs:
    for tr in m.transforms:
        frames.add((tr.header.frame_id, tr.child_frame_id))
        if tr.child_frame_id == "asteroid_fixed":
            ang = 2.0 * math.atan2(tr.transform.rotation.z, tr.transform.rotation.w)
            ref_ang = 2.0 * math.pi * tr.header.stamp.to_sec() / period
            spin_err = max(spin_err, abs(math.remainder(ang - ref_ang, 2.0 * math.pi)))
check(("asteroid_inertial", "asteroid_fixed") in frames and ("asteroid_fixed", "amigo_1/base_link") in frames,
      "tf asteroid_inertial -> asteroid_fixed -> amigo_1/base_link")
check(spin_err < 1e-9, "spin angle = 2 pi t / P (max error %.1e rad)" % spin_err)

# mesh once, all faces, latched
check(len(mesh) == 1 and len(mesh[0].points) == 3 * n_faces and mesh[0].type == mesh[0].TRIANGLE_LIST
      and mesh[0].header.frame_id == "asteroid_fixed", "mesh: one TRIANGLE_LIST with 3 x %d points" % n_faces)
check(conns["/asteroid/mesh"].get("latching") == "1", "mesh latched")

print("bag_roundtrip: %d passed, %d failed" % (npass, len(fails)))
sys.exit(1 if fails else 0)
