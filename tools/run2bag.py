#!/usr/bin/python3
"""Convert a batch run directory (amigo_sim --out DIR) into DIR/run.bag with the ROS graph's topics.

Usage: tools/run2bag.py RUN_DIR [--scenario FILE.yaml] [--period-s P] [--propellant-kg M]
                        [--rate-hz R] [--out FILE.bag]

Needs Debian's python3-rosbag and the generated amigo_msgs module (source catkin_ws/devel/setup.bash).
Only the standard library, rosbag/genpy and the message modules.

Input (what amigo_sim writes): routes.json (scenario, shape file, units, robots in CSV order),
<robot>.csv (t_s, x_m..z_m, vx_mps..vz_mps [asteroid_fixed], qx..qw [q_AB], wx_radps..wz_radps
[omega_BA_B], propellant_kg [used], mode, hop, ...), events.log (site reached/missed lines).

Output topics, types and frames as docs/ros_api.md (the graph names robots amigo_<i+1>: scenario robot i
-> namespace amigo_<i+1>; the scenario's name is kept in each connection header, key
`amigo_scenario_robot`, and in RobotStatus.robot stays the graph name):
  /clock                   rosgraph_msgs/Clock       every emitted sample time
  /tf                      tf2_msgs/TFMessage        asteroid_inertial -> asteroid_fixed (spin about +z
                                                     with the scenario's period, origin at the mesh's
                                                     uniform-density centroid as the dynamics node),
                                                     asteroid_fixed -> amigo_<i>/base_link
  /asteroid/mesh           visualization_msgs/Marker TRIANGLE_LIST of the shape, once at t = 0 (latched)
  /amigo_<i>/odom          nav_msgs/Odometry         asteroid_fixed, child amigo_<i>/base_link; twist in
                                                     the child frame (linear = v_A rotated into B)
  /amigo_<i>/robot_status  amigo_msgs/RobotStatus    the first row and every change of the CSV mode column
                                                     (latched)
  /amigo_<i>/flown_path    nav_msgs/Path             the CoM track (a pose every 0.25 m moved),
                                                     re-published every 60 s sim when it grew, and at the end
  /amigo_<i>/hop_plan      amigo_msgs/HopPlan        one per `plan: ... leg ... to [x, y, z]` line of
                                                     events.log (latched): one leg, launch_m = the CoM at
                                                     the plan time, target_m = the logged aim point (printed
                                                     to 0.01 m), burn_s = the nominal burn, tof_s = the
                                                     nominal coast; fields the log does not carry are NaN
  /amigo_<i>/planned_path  nav_msgs/Path             (latched) the plan's end points only: launch -> aim
                                                     point (the batch runner logs no predicted arc)
  /tf_static               tf2_msgs/TFMessage        (latched) every fixed joint of the URDF (--urdf, default
                                                     urdf/amigo.urdf) under each robot's prefix amigo_<i>/
  /tf (also)                                         amigo_<i>/base_link -> amigo_<i>/wheel_link: the
                                                     continuous wheel joint at the angle integrated
                                                     (trapezoidal) from the CSV's wheel_radps
With the URDF on /<robot>/robot_description (`rosparam set -t FILE`) rviz draws the robots from the bag
alone. Odom / TF / clock are downsampled to at most --rate-hz (default 2 Hz sim; every mode change and the
last row are always kept). Bag time = header stamp = sim time (t = 0 recorded at 1 ns: C++ rosbag skips time 0).
"""
import argparse
import csv
import json
import math
import os
import re
import sys

MODES = ["idle", "plan", "orient", "burn", "coast", "touchdown", "settle", "upright", "science", "done", "fault"]
FLOWN_STEP_M = 0.25
PATH_PERIOD_S = 60.0


def die(msg):
    sys.stderr.write("run2bag.py: error: %s\n" % msg)
    sys.exit(2)


def scalar_from_yaml(path, key):
    """First `key: number` of a YAML file (stdlib only; the scenario's scalars are plain)."""
    rx = re.compile(r"^\s*%s\s*:\s*([-+0-9.eE]+)" % re.escape(key))
    with open(path) as f:
        for line in f:
            m = rx.match(line)
            if m:
                return float(m.group(1))
    return None


def load_rows(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        idx = {n: j for j, n in enumerate(head)}
        need = ["t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps", "qx", "qy", "qz", "qw",
                "wx_radps", "wy_radps", "wz_radps", "propellant_kg", "mode", "hop"]
        miss = [n for n in need if n not in idx]
        if miss:
            die("%s lacks the columns %s" % (path, ", ".join(miss)))
        rows = []
        for line in r:
            if not line:
                continue
            d = {n: float(line[idx[n]]) for n in need if n != "mode"}
            d["mode"] = line[idx["mode"]]
            d["wheel_radps"] = float(line[idx["wheel_radps"]]) if "wheel_radps" in idx else 0.0
            rows.append(d)
    if not rows:
        die("%s has no rows" % path)
    return rows


def load_mesh(path, units):
    scale = 1000.0 if units == "km" else 1.0
    v, f = [], []
    with open(path) as fh:
        for line in fh:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                v.append((float(p[1]) * scale, float(p[2]) * scale, float(p[3]) * scale))
            elif p[0] == "f":
                f.append(tuple(int(x.split("/")[0]) - 1 for x in p[1:4]))
    return v, f


def rpy_to_q(r, p, y):
    """URDF rpy (fixed axes x, y, z) -> scalar-last quaternion."""
    cr, sr, cp, sp, cy, sy = (math.cos(r / 2), math.sin(r / 2), math.cos(p / 2), math.sin(p / 2),
                              math.cos(y / 2), math.sin(y / 2))
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def load_urdf_joints(path):
    """[(type, parent, child, xyz, q_parent_child, axis)] of every joint of a URDF (stdlib XML)."""
    import xml.etree.ElementTree as ET
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        die("URDF '%s': %s" % (path, e))
    out = []
    for j in root.findall("joint"):
        par, ch = j.find("parent"), j.find("child")
        if par is None or ch is None:
            die("URDF '%s': joint %s lacks parent/child" % (path, j.get("name")))
        o = j.find("origin")
        xyz = [float(x) for x in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
        rpy = [float(x) for x in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
        ax = j.find("axis")
        axis = [float(x) for x in (ax.get("xyz", "1 0 0") if ax is not None else "1 0 0").split()]
        out.append((j.get("type"), par.get("link"), ch.get("link"), xyz, rpy_to_q(*rpy), axis))
    return out


def q_mul(a, b):
    """a * b, scalar-last."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


PLAN_RX = re.compile(r"^([-+0-9.eE]+) (\S+) plan: (?:site|intermediate) leg [-+0-9.eE]+ m to "
                     r"\[([-+0-9.eE]+), ([-+0-9.eE]+), ([-+0-9.eE]+)\], lift-off ([-+0-9.eE]+) s .*?"
                     r"nominal burn ([-+0-9.eE]+) s .*?coast ([-+0-9.eE]+) s")


def centroid(v, f):
    """Uniform-density polyhedron centroid (signed tetrahedra from the origin)."""
    vol = 0.0
    c = [0.0, 0.0, 0.0]
    for a, b, cc in f:
        A, B, C = v[a], v[b], v[cc]
        d = (A[0] * (B[1] * C[2] - B[2] * C[1]) - A[1] * (B[0] * C[2] - B[2] * C[0])
             + A[2] * (B[0] * C[1] - B[1] * C[0])) / 6.0
        vol += d
        for k in range(3):
            c[k] += d * (A[k] + B[k] + C[k]) / 4.0
    if abs(vol) < 1e-30:
        return [0.0, 0.0, 0.0]
    return [x / vol for x in c]


def q_conj_rotate(q, v):
    """R(q)^T v for a scalar-last unit quaternion q (maps A -> B when q = q_AB)."""
    x, y, z, w = -q[0], -q[1], -q[2], q[3]
    # t = 2 qv x v ; v' = v + w t + qv x t
    tx = 2.0 * (y * v[2] - z * v[1])
    ty = 2.0 * (z * v[0] - x * v[2])
    tz = 2.0 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--scenario", help="the scenario YAML (body.period_s, params.propellant_kg)")
    ap.add_argument("--period-s", type=float, help="spin period [s] (overrides the scenario)")
    ap.add_argument("--propellant-kg", type=float, help="propellant load [kg] (default: scenario, else config/actuators.yaml)")
    ap.add_argument("--rate-hz", type=float, default=2.0, help="max odom/TF/clock rate per sim second (default 2)")
    ap.add_argument("--out", help="bag file (default RUN_DIR/run.bag)")
    ap.add_argument("--urdf", help="robot URDF for /tf_static and the wheel joint (default urdf/amigo.urdf)")
    a = ap.parse_args()
    if not (a.rate_hz > 0.0 and math.isfinite(a.rate_hz)):
        die("--rate-hz must be a positive number")
    try:
        import genpy
        import rosbag
        from amigo_msgs.msg import HopLeg, HopPlan, RobotStatus
        from geometry_msgs.msg import Point, PoseStamped, TransformStamped
        from nav_msgs.msg import Odometry, Path
        from rosgraph_msgs.msg import Clock
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import Marker
    except ImportError as e:
        die("%s (install python3-rosbag and source catkin_ws/devel/setup.bash for amigo_msgs)" % e)

    rd = a.run_dir
    rp = os.path.join(rd, "routes.json")
    if not os.path.isfile(rp):
        die("%s has no routes.json (not an amigo_sim run directory?)" % rd)
    routes = json.load(open(rp))
    scen_name = routes.get("scenario", "?")
    period = a.period_s
    if period is None and a.scenario:
        if not os.path.isfile(a.scenario):
            die("scenario '%s' not found" % a.scenario)
        period = scalar_from_yaml(a.scenario, "period_s")
    if period is None or not (period > 0.0 and math.isfinite(period)):
        die("no valid spin period: give --scenario FILE.yaml (body.period_s) or --period-s")
    load = a.propellant_kg
    if load is None and a.scenario:
        load = scalar_from_yaml(a.scenario, "propellant_kg")
    if load is None:
        act = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", "actuators.yaml")
        load = scalar_from_yaml(act, "propellant_kg") if os.path.isfile(act) else None
    if load is None:
        load = float("nan")

    robots = routes.get("robots", [])
    if not robots:
        die("routes.json lists no robots")
    data = []
    for i, r in enumerate(robots):
        p = os.path.join(rd, r["name"] + ".csv")
        if not os.path.isfile(p):
            die("%s missing (robot %s of routes.json)" % (p, r["name"]))
        data.append(("amigo_%d" % (i + 1), r["name"], load_rows(p)))

    # finished sites per robot (route index of the current target) and the plans, from events.log
    done_at = {r["name"]: [] for r in robots}
    plans = {r["name"]: [] for r in robots}   # (t, target, lift-off s, burn s, coast s)
    up_at = {}                                # robot -> times of the transitions into UPRIGHT
    ev = os.path.join(rd, "events.log")
    if os.path.isfile(ev):
        up_at = {r["name"]: [] for r in robots}
        rx_up = re.compile(r"^([-+0-9.eE]+) (\S+) \w+ -> upright \(")
        for line in open(ev):
            m = rx_up.match(line)
            if m and m.group(2) in up_at:
                up_at[m.group(2)].append(float(m.group(1)))
        rx = re.compile(r"^([-+0-9.eE]+) (\S+) site \d+ (reached|missed)")
        for line in open(ev):
            m = rx.match(line)
            if m and m.group(2) in done_at:
                done_at[m.group(2)].append(float(m.group(1)))
            m = PLAN_RX.match(line)
            if m and m.group(2) in plans:
                g = [float(x) for x in m.group(3, 4, 5, 6, 7, 8)]
                plans[m.group(2)].append((float(m.group(1)), tuple(g[0:3]), g[3], g[4], g[5]))
    urdf = a.urdf or os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "urdf", "amigo.urdf")
    if not os.path.isfile(urdf):
        die("URDF '%s' not found (--urdf)" % urdf)
    joints = load_urdf_joints(urdf)
    wheel = [jt for jt in joints if jt[0] in ("continuous", "revolute")]

    shape = routes.get("shape", "")
    if not os.path.isfile(shape):
        die("shape file '%s' (routes.json) not found" % shape)
    verts, faces = load_mesh(shape, routes.get("units", "km"))
    r_CO = centroid(verts, faces)
    rate = 2.0 * math.pi / period
    min_dt = 1.0 / a.rate_hz

    def T(sec):
        return genpy.Time.from_sec(sec)

    def RT(sec):
        # record (bag) time: C++ rosbag (rosbag play, rqt_bag) skips index entries below ros::TIME_MIN =
        # 1 ns ("contains invalid time"), so the t = 0 messages (the latched mesh and tf_static, the first
        # odom / status) are written at 1 ns; header stamps stay the sim time
        return genpy.Time(0, 1) if sec < 1e-9 else T(sec)

    def spin_tf(t):
        h = 0.5 * rate * t
        q = (0.0, 0.0, math.sin(h), math.cos(h))
        c, s = math.cos(rate * t), math.sin(rate * t)
        tr = TransformStamped()
        tr.header.stamp = T(t)
        tr.header.frame_id = "asteroid_inertial"
        tr.child_frame_id = "asteroid_fixed"
        tr.transform.translation.x = -(c * r_CO[0] - s * r_CO[1])
        tr.transform.translation.y = -(s * r_CO[0] + c * r_CO[1])
        tr.transform.translation.z = -r_CO[2]
        tr.transform.rotation.x, tr.transform.rotation.y, tr.transform.rotation.z, tr.transform.rotation.w = q
        return tr

    out = a.out or os.path.join(rd, "run.bag")
    tmp = out + ".part"
    hdr_common = {"amigo_scenario": scen_name, "amigo_source": "tools/run2bag.py (batch runner amigo_sim)"}

    # selection of emitted rows per robot: <= rate_hz, plus every mode change, plus the last row
    sel = []
    for ns, sname, rows in data:
        keep = []
        last_t = -1e300
        for j, row in enumerate(rows):
            change = j == 0 or row["mode"] != rows[j - 1]["mode"]
            if change or j == len(rows) - 1 or row["t_s"] - last_t >= min_dt - 1e-9:
                keep.append(j)
                last_t = row["t_s"]
        sel.append(keep)

    # entries into UPRIGHT up to each row (the batch runner's uprighting_events): the `X -> upright (...)`
    # transitions of events.log (a retry is upright -> upright, invisible in the CSV's mode column); the
    # CSV's mode changes only without an events.log
    up_count = []
    for ns, sname, rows in data:
        c, n_up = [], 0
        ev_t = up_at.get(sname)
        for j, row in enumerate(rows):
            if ev_t is not None:
                n_up = sum(1 for te in ev_t if te <= row["t_s"] + 1e-9)
            elif j > 0 and row["mode"] == "upright" and rows[j - 1]["mode"] != "upright":
                n_up += 1
            c.append(n_up)
        up_count.append(c)

    # timeline: (t, robot index, row index)
    events = []
    for k, keep in enumerate(sel):
        rows = data[k][2]
        for j in keep:
            events.append((rows[j]["t_s"], k, j))
    events.sort()

    # LZ4 (python3-roslz4, a dependency of python3-rosbag): BZ2 took ~50 of 110 s on itokawa_figure9
    with rosbag.Bag(tmp, "w", compression=rosbag.Compression.LZ4) as bag:
        def hdr(topic, msg, extra=None, latched=False):
            # rosbag needs the full connection header when one is given
            h = {"topic": topic, "type": msg._type, "md5sum": msg._md5sum, "message_definition": msg._full_text}
            h.update(hdr_common)
            if extra:
                h.update(extra)
            if latched:
                h["latching"] = "1"
            return h

        m = Marker()
        m.header.frame_id = "asteroid_fixed"
        m.header.stamp = T(0.0)
        m.ns = "asteroid"
        m.id = 0
        m.type = Marker.TRIANGLE_LIST
        m.action = Marker.ADD
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = m.scale.z = 1.0
        m.color.r = m.color.g = m.color.b = 0.6
        m.color.a = 1.0
        m.frame_locked = True
        pts = []
        for fa in faces:
            for vi in fa:
                v = verts[vi]
                pts.append(Point(v[0], v[1], v[2]))
        m.points = pts
        t0 = min(e[0] for e in events)
        bag.write("/asteroid/mesh", m, RT(t0), connection_header=hdr("/asteroid/mesh", m, {"amigo_shape": shape}, latched=True))

        def joint_tf(ns, jt, t, angle=0.0):
            typ, par, ch, xyz, q, axis = jt
            tr = TransformStamped()
            tr.header.stamp = T(t)
            tr.header.frame_id = ns + "/" + par
            tr.child_frame_id = ns + "/" + ch
            tr.transform.translation.x, tr.transform.translation.y, tr.transform.translation.z = xyz
            if angle != 0.0:
                n = math.sqrt(sum(x * x for x in axis)) or 1.0
                h = 0.5 * angle
                q = q_mul(q, (math.sin(h) * axis[0] / n, math.sin(h) * axis[1] / n, math.sin(h) * axis[2] / n, math.cos(h)))
            tr.transform.rotation.x, tr.transform.rotation.y, tr.transform.rotation.z, tr.transform.rotation.w = q
            return tr

        # the URDF's fixed joints of every robot, once (latched), as robot_state_publisher sends them
        st_msg = TFMessage()
        for ns, _, _ in data:
            for jt in joints:
                if jt[0] == "fixed":
                    st_msg.transforms.append(joint_tf(ns, jt, t0))
        if st_msg.transforms:
            bag.write("/tf_static", st_msg, RT(t0), connection_header=hdr("/tf_static", st_msg, {"amigo_urdf": urdf}, latched=True))

        # the logged plans: hop_plan + planned_path (launch -> aim point), time-ordered with the rest below
        plan_events = []
        for k, (ns, sname, rows) in enumerate(data):
            for (tp, tgt, lift_s, burn_s, coast_s) in plans[sname]:
                plan_events.append((tp, k, tgt, lift_s, burn_s, coast_s))
        plan_events.sort()
        nan = float("nan")

        def write_plan(ev_):
            tp, k, tgt, lift_s, burn_s, coast_s = ev_
            ns, sname, rows = data[k]
            j = max(0, max((i for i, r in enumerate(rows) if r["t_s"] <= tp + 1e-9), default=0))
            x0 = (rows[j]["x_m"], rows[j]["y_m"], rows[j]["z_m"])
            hp = HopPlan()
            hp.header.stamp = T(tp)
            hp.header.frame_id = "asteroid_fixed"
            hp.robot = ns
            leg = HopLeg()
            leg.launch_m = Point(*x0)
            leg.target_m = Point(*tgt)
            leg.burn_dir.x = leg.burn_dir.y = leg.burn_dir.z = nan
            leg.burn_s = burn_s
            leg.burn_end_position_m = Point(nan, nan, nan)
            leg.burn_end_velocity_mps.x = leg.burn_end_velocity_mps.y = leg.burn_end_velocity_mps.z = nan
            leg.tof_s = coast_s
            leg.landing_m = Point(nan, nan, nan)
            leg.landing_error_m = leg.dv_mps = leg.propellant_kg = nan
            hp.legs = [leg]
            hp.total_dv_mps = hp.total_propellant_kg = hp.plan_wall_s = nan
            bag.write("/%s/hop_plan" % ns, hp, RT(tp), connection_header=hdr("/%s/hop_plan" % ns, hp, {"amigo_scenario_robot": sname}, latched=True))
            pp = Path()
            pp.header.stamp = T(tp)
            pp.header.frame_id = "asteroid_fixed"
            for (tt, p) in ((tp, x0), (tp + lift_s + burn_s + coast_s, tgt)):
                ps = PoseStamped()
                ps.header.stamp = T(tt)
                ps.header.frame_id = "asteroid_fixed"
                ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = p
                ps.pose.orientation.w = 1.0
                pp.poses.append(ps)
            bag.write("/%s/planned_path" % ns, pp, RT(tp), connection_header=hdr("/%s/planned_path" % ns, pp, {"amigo_scenario_robot": sname}, latched=True))
        ip = 0
        wheel_angle = [0.0 for _ in data]
        wheel_last = [None for _ in data]   # (t, wheel_radps) of the robot's previous row

        flown = [[] for _ in data]      # poses (t, x, y, z, q) per robot
        flown_pub = [0 for _ in data]  # poses count at the last publication
        flown_ps = [[] for _ in data]  # the PoseStamped of flown[k], built once
        next_path_t = [t0 + PATH_PERIOD_S for _ in data]

        def write_path(k, t):
            ns = data[k][0]
            p = Path()
            p.header.stamp = T(t)
            p.header.frame_id = "asteroid_fixed"
            # the poses are built once and shared by every re-publication (each Path is written at once)
            for (tp, x, y, z, q) in flown[k][len(flown_ps[k]):]:
                ps = PoseStamped()
                ps.header.stamp = T(tp)
                ps.header.frame_id = "asteroid_fixed"
                ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = x, y, z
                ps.pose.orientation.x, ps.pose.orientation.y, ps.pose.orientation.z, ps.pose.orientation.w = q
                flown_ps[k].append(ps)
            p.poses = list(flown_ps[k])
            bag.write("/%s/flown_path" % ns, p, RT(t), connection_header=hdr("/%s/flown_path" % ns, p, {"amigo_scenario_robot": data[k][1]}, latched=True))
            flown_pub[k] = len(flown[k])

        i = 0
        n = len(events)
        last_clock = None
        while i < n:
            t = events[i][0]
            group = []
            while i < n and events[i][0] == t:
                group.append(events[i])
                i += 1
            while ip < len(plan_events) and plan_events[ip][0] <= t + 1e-9:
                write_plan(plan_events[ip])
                ip += 1
            if last_clock is None or t > last_clock:
                c = Clock()
                c.clock = T(t)
                bag.write("/clock", c, RT(t), connection_header=hdr("/clock", c))
                last_clock = t
            tfm = TFMessage()
            tfm.transforms.append(spin_tf(t))
            for (_, k, j) in group:
                ns, sname, rows = data[k]
                row = rows[j]
                q = (row["qx"], row["qy"], row["qz"], row["qw"])
                tr = TransformStamped()
                tr.header.stamp = T(t)
                tr.header.frame_id = "asteroid_fixed"
                tr.child_frame_id = ns + "/base_link"
                tr.transform.translation.x, tr.transform.translation.y, tr.transform.translation.z = (
                    row["x_m"], row["y_m"], row["z_m"])
                tr.transform.rotation.x, tr.transform.rotation.y, tr.transform.rotation.z, tr.transform.rotation.w = q
                tfm.transforms.append(tr)
                # wheel angle: trapezoidal integral of the wheel speed over every CSV row up to this one
                for jj in range(0 if wheel_last[k] is None else wheel_last[k][2] + 1, j + 1):
                    rr = rows[jj]
                    if wheel_last[k] is not None:
                        wheel_angle[k] += 0.5 * (rr["wheel_radps"] + wheel_last[k][1]) * (rr["t_s"] - wheel_last[k][0])
                    wheel_last[k] = (rr["t_s"], rr["wheel_radps"], jj)
                for jt in wheel:
                    tfm.transforms.append(joint_tf(ns, jt, t, math.fmod(wheel_angle[k], 2.0 * math.pi)))

                o = Odometry()
                o.header.stamp = T(t)
                o.header.frame_id = "asteroid_fixed"
                o.child_frame_id = ns + "/base_link"
                o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z = row["x_m"], row["y_m"], row["z_m"]
                (o.pose.pose.orientation.x, o.pose.pose.orientation.y, o.pose.pose.orientation.z,
                 o.pose.pose.orientation.w) = q
                vb = q_conj_rotate(q, (row["vx_mps"], row["vy_mps"], row["vz_mps"]))
                o.twist.twist.linear.x, o.twist.twist.linear.y, o.twist.twist.linear.z = vb
                o.twist.twist.angular.x, o.twist.twist.angular.y, o.twist.twist.angular.z = (
                    row["wx_radps"], row["wy_radps"], row["wz_radps"])
                bag.write("/%s/odom" % ns, o, RT(t), connection_header=hdr("/%s/odom" % ns, o, {"amigo_scenario_robot": sname}))

                if j == 0 or row["mode"] != rows[j - 1]["mode"]:
                    s = RobotStatus()
                    s.header.stamp = T(t)
                    s.header.frame_id = ns + "/base_link"
                    s.robot = ns
                    s.mode = MODES.index(row["mode"]) if row["mode"] in MODES else RobotStatus.MODE_SAFE
                    s.mode_name = row["mode"]
                    prev = rows[j - 1]["mode"] if j > 0 else row["mode"]
                    s.previous_mode = MODES.index(prev) if prev in MODES else RobotStatus.MODE_SAFE
                    s.site_index = sum(1 for te in done_at[sname] if te <= t + 1e-9)
                    hop = int(row["hop"])
                    s.hops_done = max(0, hop - 1) if row["mode"] in ("burn", "coast") else hop
                    s.propellant_kg = load - row["propellant_kg"]
                    s.faults = 0
                    s.uprighting_events = up_count[k][j]  # entries into UPRIGHT so far (as summary.json counts)
                    bag.write("/%s/robot_status" % ns, s, RT(t), connection_header=hdr("/%s/robot_status" % ns, s, {"amigo_scenario_robot": sname}, latched=True))

                fl = flown[k]
                if not fl or math.dist(fl[-1][1:4], (row["x_m"], row["y_m"], row["z_m"])) >= FLOWN_STEP_M:
                    fl.append((t, row["x_m"], row["y_m"], row["z_m"], q))
                if t >= next_path_t[k]:
                    if len(fl) > flown_pub[k]:
                        write_path(k, t)
                    next_path_t[k] = t + PATH_PERIOD_S
            bag.write("/tf", tfm, RT(t), connection_header=hdr("/tf", tfm))
        t_end = events[-1][0]
        while ip < len(plan_events):
            write_plan(plan_events[ip])
            ip += 1
        for k in range(len(data)):
            ns, sname, rows = data[k]
            last = rows[-1]
            if flown[k] and flown[k][-1][0] != last["t_s"]:
                flown[k].append((last["t_s"], last["x_m"], last["y_m"], last["z_m"],
                                 (last["qx"], last["qy"], last["qz"], last["qw"])))
            write_path(k, t_end)
    os.replace(tmp, out)
    print(out)


if __name__ == "__main__":
    main()
