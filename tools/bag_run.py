#!/usr/bin/python3
"""A run directory (the format tools/report.py reads) rebuilt from the documented ROS topics.

Shared by `tools/report.py --from-bag FILE.bag` (the messages read from the bag with rosbag's Python API)
and `tools/bag_listener.py` (the same messages received live while `rosbag play` or a running graph
publishes them): both feed a BagRun the (topic, message) pairs and write the same files, so a live
replay and a direct read of one bag give the same figures.

Topics used (docs/ros_api.md): /asteroid/mesh (visualization_msgs/Marker TRIANGLE_LIST, asteroid_fixed),
/<robot>/odom (nav_msgs/Odometry), /<robot>/robot_status (amigo_msgs/RobotStatus),
/<robot>/hop_plan (amigo_msgs/HopPlan); <robot> = amigo_<i>. Anything else is ignored (/clock
too: sim time = the span of the robot topics' stamps; a player kept alive with -k goes on publishing it).

Derived figures, defined as the batch runner (src/amigo_swarm/src/mission/mission.c) defines them:
  hops              the largest RobotStatus.hops_done seen
  landing_errors_m  at every entry into SCIENCE preceded by a plan not yet landed (mission.c on_landed:
                    `leg_valid`): |closest surface point to the CoM - target_m of the latest hop_plan|;
                    the CoM = the last odom at or before the status stamp; the surface = the mesh
  propellant_kg     used: first RobotStatus.propellant_kg (left) - last
  uprighting_events the last RobotStatus.uprighting_events
  sites             with --scenario: the scenario's sites; without: the distinct plan targets (0.01 m)
  sites_reached     sites with a landing (rest point on the surface) within site_tolerance_m of them
                    (scenario params.site_tolerance_m, else 5 m: amigo_sim's default)
Written: summary.json ("source": "rosbag"; wall_time_s and realtime_factor NaN: a bag carries no wall
time), routes.json (shape = mesh.obj in the directory, units m), mesh.obj (the marker's triangles),
<robot>.csv (t_s, x_m..z_m, vx_mps..vz_mps [asteroid_fixed], qx..qw [q_AB], wx_radps..wz_radps
[omega_BA_B], propellant_kg [used]), <robot>_status.csv (the robot_status stream: t_s, mode, hops_done,
propellant_left_kg, uprighting_events). No mode / hop / attitude-error columns: the target attitude is on no
recorded topic, so report.py draws no per-hop attitude plots for such a directory.
Standard library + numpy; the message objects come from the caller (no ROS import here).
"""
import json
import math
import os
import re

import numpy as np

ROBOT_RX = re.compile(r"^/?(amigo_(\d+))/(odom|robot_status|hop_plan)$")
MODE_SCIENCE = 8
SITE_TOLERANCE_DEFAULT_M = 5.0  # amigo_sim's params.site_tolerance_m default (routes.json of a batch run)


def closest_on_mesh(p, A, B, C):
    """Closest point to p on the triangles (A[i], B[i], C[i]) (Ericson, Real-Time Collision Detection
    5.1.5, vectorised over the faces). Returns (point, distance)."""
    ab, ac, ap = B - A, C - A, p - A
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    bp = p - B
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    cp = p - C
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        den = 1.0 / (va + vb + vc)
        v = vb * den
        w = vc * den
        res = A + ab * v[:, None] + ac * w[:, None]          # interior
        # edges
        t_ab = d1 / (d1 - d3)
        m_ab = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        res = np.where(m_ab[:, None], A + ab * t_ab[:, None], res)
        t_ac = d2 / (d2 - d6)
        m_ac = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        res = np.where(m_ac[:, None], A + ac * t_ac[:, None], res)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        m_bc = (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)
        res = np.where(m_bc[:, None], B + (C - B) * t_bc[:, None], res)
    # vertices (checked last: they take precedence)
    res = np.where(((d3 >= 0) & (d4 <= d3))[:, None], B, res)
    res = np.where(((d6 >= 0) & (d5 <= d6))[:, None], C, res)
    res = np.where(((d1 <= 0) & (d2 <= 0))[:, None], A, res)
    dist = np.linalg.norm(res - p, axis=1)
    i = int(np.nanargmin(dist))
    return res[i], float(dist[i])


def rotate(q, v):
    """R(q) v, q scalar-last (maps B -> A when q = q_AB)."""
    x, y, z, w = q
    tx = 2.0 * (y * v[2] - z * v[1])
    ty = 2.0 * (z * v[0] - x * v[2])
    tz = 2.0 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx))


class BagRun:
    """Collects the documented topics of one run; write() turns them into a run directory."""

    def __init__(self):
        self.mesh = None          # (points Nx3) of the TRIANGLE_LIST in asteroid_fixed
        self.t_first = None
        self.t_last = None
        self.odom = {}            # ns -> list of (t, x, y, z, vxA, vyA, vzA, qx, qy, qz, qw, wx, wy, wz)
        self.status = {}          # ns -> list of (t, mode, hops_done, propellant_left, uprighting_events)
        self.plans = {}           # ns -> list of (t, target xyz)
        self.counts = {}          # topic -> messages received

    def _stamp(self, t):
        if self.t_first is None or t < self.t_first:
            self.t_first = t
        if self.t_last is None or t > self.t_last:
            self.t_last = t

    def add(self, topic, msg):
        """Feed one message (any topic; unknown ones are ignored)."""
        self.counts[topic] = self.counts.get(topic, 0) + 1
        if topic in ("/asteroid/mesh", "asteroid/mesh"):
            if msg.type != msg.TRIANGLE_LIST or msg.header.frame_id != "asteroid_fixed":
                return
            P = np.array([[p.x, p.y, p.z] for p in msg.points], dtype=float)
            q = msg.pose.orientation
            qq = (q.x, q.y, q.z, q.w) if (q.x, q.y, q.z, q.w) != (0.0, 0.0, 0.0, 0.0) else (0.0, 0.0, 0.0, 1.0)
            s = np.array([msg.scale.x or 1.0, msg.scale.y or 1.0, msg.scale.z or 1.0])
            o = msg.pose.position
            P = np.array([rotate(qq, r * s) for r in P]) + np.array([o.x, o.y, o.z]) if qq != (0.0, 0.0, 0.0, 1.0) \
                else P * s + np.array([o.x, o.y, o.z])
            self.mesh = P[: 3 * (len(P) // 3)]
            return
        m = ROBOT_RX.match(topic)
        if not m:
            return
        ns, what = m.group(1), m.group(3)
        t = msg.header.stamp.to_sec()
        self._stamp(t)
        if what == "odom":
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            qv = (q.x, q.y, q.z, q.w)
            l, a = msg.twist.twist.linear, msg.twist.twist.angular
            vA = rotate(qv, (l.x, l.y, l.z))   # the twist is in the child frame (nav_msgs convention)
            self.odom.setdefault(ns, []).append((t, p.x, p.y, p.z) + tuple(vA) + qv + (a.x, a.y, a.z))
        elif what == "robot_status":
            self.status.setdefault(ns, []).append((t, int(msg.mode), int(msg.hops_done), float(msg.propellant_kg),
                                                   int(msg.uprighting_events)))
        elif what == "hop_plan":
            if msg.legs:
                g = msg.legs[0].target_m   # the graph flies the first leg and re-plans after it
                self.plans.setdefault(ns, []).append((t, (g.x, g.y, g.z)))

    def robots(self):
        """Graph namespaces seen, in index order (amigo_1, amigo_2, ...)."""
        names = set(self.odom) | set(self.status)
        return sorted(names, key=lambda n: int(n.rsplit("_", 1)[1]))

    def _surface(self):
        if self.mesh is None or len(self.mesh) < 3:
            return None
        M = self.mesh.reshape(-1, 3, 3)
        return M[:, 0, :], M[:, 1, :], M[:, 2, :]

    def _rest_point(self, ns, t, tri):
        od = self.odom.get(ns, [])
        ts = [o[0] for o in od]
        j = max((i for i, x in enumerate(ts) if x <= t + 1e-9), default=None)
        if j is None:
            return None
        c = np.array(od[j][1:4])
        if tri is None:
            return c
        return closest_on_mesh(c, *tri)[0]

    def figures(self, scenario=None):
        """[{name (graph), sites_m, hops, landing_errors_m, rest_points, propellant_kg, uprighting_events}]."""
        tri = self._surface()
        out = []
        for ns in self.robots():
            st = sorted(self.status.get(ns, []), key=lambda s: s[0])
            plans = sorted(self.plans.get(ns, []), key=lambda p: p[0])
            errs, rests = [], []
            last_landing = -math.inf
            prev_mode = None
            for (t, mode, _, _, _) in st:
                if mode == MODE_SCIENCE and prev_mode != MODE_SCIENCE:
                    pend = [p for p in plans if last_landing < p[0] <= t + 1e-9]
                    if pend:
                        r = self._rest_point(ns, t, tri)
                        if r is not None:
                            errs.append(float(np.linalg.norm(np.array(r) - np.array(pend[-1][1]))))
                            rests.append([float(x) for x in r])
                        last_landing = t
                prev_mode = mode
            out.append({
                "ns": ns,
                "hops": max((s[2] for s in st), default=0),
                "landing_errors_m": errs,
                "rest_points_m": rests,
                "propellant_kg": (st[0][3] - st[-1][3]) if st else float("nan"),
                "uprighting_events": st[-1][4] if st else 0,
                "plan_targets_m": [list(p[1]) for p in plans],
            })
        return out

    def write(self, out_dir, scenario=None, scenario_path=None):
        """Write summary.json, routes.json, mesh.obj, <robot>.csv into out_dir; returns the summary dict.
        scenario: the parsed scenario YAML (dict) or None."""
        os.makedirs(out_dir, exist_ok=True)
        figs = self.figures()
        sc_robots = (scenario or {}).get("robots") or []
        tol = float(((scenario or {}).get("params") or {}).get("site_tolerance_m", SITE_TOLERANCE_DEFAULT_M))
        robots_sum, routes = [], []
        for f in figs:
            k = int(f["ns"].rsplit("_", 1)[1]) - 1
            name = sc_robots[k]["name"] if 0 <= k < len(sc_robots) and "name" in sc_robots[k] else f["ns"]
            if 0 <= k < len(sc_robots):
                sites = [list(map(float, s)) for s in sc_robots[k].get("sites_m", [])]
            else:
                sites = []
                for t in f["plan_targets_m"]:
                    if not any(math.dist(t, s) < 0.01 for s in sites):
                        sites.append(list(t))
            reached = sum(1 for s in sites if any(math.dist(s, r) <= tol for r in f["rest_points_m"]))
            od = self.odom.get(f["ns"], [])
            start = list(od[0][1:4]) if od else (list(sc_robots[k]["start_m"]) if 0 <= k < len(sc_robots) else [0, 0, 0])
            robots_sum.append({"name": name, "sites_planned": len(sites), "sites_reached": reached, "hops": f["hops"],
                               "landing_errors_m": [round(e, 6) for e in f["landing_errors_m"]],
                               "propellant_kg": f["propellant_kg"], "uprighting_events": f["uprighting_events"],
                               "graph_name": f["ns"]})
            routes.append({"name": name, "start_m": start, "sites_m": sites})
            # time history; propellant used = load - left from the latest status
            st = sorted(self.status.get(f["ns"], []), key=lambda s: s[0])
            load = st[0][3] if st else float("nan")
            with open(os.path.join(out_dir, name + ".csv"), "w") as fh:
                fh.write("t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,qx,qy,qz,qw,wx_radps,wy_radps,wz_radps,propellant_kg\n")
                js = 0
                for o in sorted(od, key=lambda o: o[0]):
                    while js + 1 < len(st) and st[js + 1][0] <= o[0] + 1e-9:
                        js += 1
                    used = (load - st[js][3]) if st and st[js][0] <= o[0] + 1e-9 else 0.0
                    fh.write(",".join("%.9g" % v for v in o) + ",%.9g\n" % used)
            with open(os.path.join(out_dir, name + "_status.csv"), "w") as fh:
                fh.write("t_s,mode,hops_done,propellant_left_kg,uprighting_events\n")
                for x in st:
                    fh.write("%.9g,%d,%d,%.9g,%d\n" % x)
        shape = os.path.join(os.path.abspath(out_dir), "mesh.obj")
        if self.mesh is not None:
            with open(shape, "w") as fh:
                fh.write("# /asteroid/mesh (visualization_msgs/Marker TRIANGLE_LIST), asteroid_fixed, metres\n")
                for p in self.mesh:
                    fh.write("v %.9g %.9g %.9g\n" % tuple(p))
                for i in range(len(self.mesh) // 3):
                    fh.write("f %d %d %d\n" % (3 * i + 1, 3 * i + 2, 3 * i + 3))
        t0 = self.t_first if self.t_first is not None else 0.0
        t1 = self.t_last if self.t_last is not None else 0.0
        summary = {"scenario": (scenario or {}).get("scenario", "rosbag"), "source": "rosbag",
                   "sim_time_s": t1 - t0, "wall_time_s": float("nan"), "realtime_factor": float("nan"),
                   "robots": robots_sum, "messages": dict(sorted(self.counts.items())),
                   # landing errors from the surface point under the CoM (as amigo_sim) when the mesh came
                   "landing_point": "surface" if self.mesh is not None else "com (no /asteroid/mesh received)"}
        with open(os.path.join(out_dir, "summary.json"), "w") as fh:
            json.dump(summary, fh, indent=1)
            fh.write("\n")
        doc = {"scenario": summary["scenario"], "body": ((scenario or {}).get("body") or {}).get("name", "the asteroid"),
               "shape": shape if self.mesh is not None else "", "units": "m", "site_tolerance_m": tol,
               "source": "rosbag", "scenario_file": scenario_path, "robots": routes}
        with open(os.path.join(out_dir, "routes.json"), "w") as fh:
            json.dump(doc, fh, indent=1)
            fh.write("\n")
        return summary


def refuse_foreign_dir(d):
    """ValueError when d holds a run directory not written by BagRun.write (it would be overwritten)."""
    sp = os.path.join(d, "summary.json")
    if os.path.exists(sp):
        try:
            src = json.load(open(sp)).get("source")
        except ValueError:
            src = None
        if src != "rosbag":
            raise ValueError("%s already holds a run (summary.json not rebuilt from a bag): give another directory" % d)


def load_scenario(path):
    """The scenario YAML as a dict (python3-yaml), or None for None."""
    if path is None:
        return None
    import yaml
    with open(path) as fh:
        d = yaml.safe_load(fh)
    if not isinstance(d, dict):
        raise ValueError("%s: not a YAML mapping" % path)
    return d


def from_bag(path):
    """A BagRun fed every message of a bag file (rosbag's Python API)."""
    import rosbag
    br = BagRun()
    with rosbag.Bag(path) as bag:
        topics = [t for t in bag.get_type_and_topic_info().topics
                  if t.lstrip("/") == "asteroid/mesh" or ROBOT_RX.match(t)]
        for topic, msg, _ in bag.read_messages(topics=topics):
            br.add(topic, msg)
    return br
