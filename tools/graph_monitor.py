#!/usr/bin/python3
"""Watch a running ROS-graph mission and write its run directory (issue 7 item 1, `./amigo run`).

Usage (a roscore with the swarm launched, /use_sim_time true):
    tools/graph_monitor.py --scenario SCENARIO.yaml --out DIR [--t-max S] [--wall-max S]
                           [--robots N] [--propellant-kg KG]

Subscribes /clock, /amigo_<i>/robot_status (amigo_msgs/RobotStatus, the sequencer node's: the on-board
hop executive's route bookkeeping) and /amigo_<i>/events (std_msgs/String, its event texts) for the
scenario's robots i = 1..N. While the mission runs it prints one progress line (sim time, hops done,
robots active, achieved real-time factor) on stderr. It stops when every robot's route is done (or
the robot is SAFE), when the sim time reaches --t-max (default: the scenario's params.t_max_s) or
after --wall-max wall seconds (default 1800), and writes in DIR:
  summary.json  {"scenario","sim_time_s","wall_time_s","realtime_factor","robots":[{"name",
                "sites_planned","sites_reached","hops","landing_errors_m","propellant_kg",
                "uprighting_events"}], "source": "ros_graph", "stop_reason", "bounces"...}
  events.log    "<sim time> <robot> <text>" lines, as the batch runner writes them
Robot names in summary.json are the scenario's (robots[i].name), mapped from the graph's amigo_<i+1>.
Exit status 0 when it wrote the summary, 2 on bad arguments, 3 when no robot ever reported.
Needs rospy, python3-yaml and the catkin devel space (amigo_msgs).
"""
import argparse
import json
import os
import re
import sys
import threading
import time

import yaml


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--t-max", type=float, default=None)
    ap.add_argument("--wall-max", type=float, default=1800.0)
    ap.add_argument("--robots", type=int, default=None, help="robot count (default: the scenario's)")
    ap.add_argument("--propellant-kg", type=float, default=None,
                    help="initial propellant per robot (default: the scenario's params.propellant_kg or 0.010)")
    ap.add_argument("--progress-s", type=float, default=1.0, help="progress-line period in wall seconds (0: none)")
    return ap.parse_args(argv)


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        sc = yaml.safe_load(open(a.scenario)) or {}
    except (OSError, yaml.YAMLError) as e:
        sys.stderr.write("graph_monitor.py: cannot read scenario %s: %s\n" % (a.scenario, e))
        return 2
    robots_sc = sc.get("robots") or []
    n = a.robots if a.robots is not None else len(robots_sc)
    if n <= 0:
        sys.stderr.write("graph_monitor.py: the scenario has no robots\n")
        return 2
    params = sc.get("params") or {}
    t_max = a.t_max if a.t_max is not None else float(params.get("t_max_s", 43200.0))
    prop0 = a.propellant_kg if a.propellant_kg is not None else float(params.get("propellant_kg", 0.010))
    names = [(robots_sc[i].get("name") if i < len(robots_sc) and robots_sc[i].get("name") else "amigo_%d" % (i + 1))
             for i in range(n)]
    os.makedirs(a.out, exist_ok=True)

    import rospy
    from amigo_msgs.msg import RobotStatus
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String

    lock = threading.Lock()
    status = [None] * n
    events = []
    clock = {"t": 0.0}

    def on_clock(m):
        with lock:
            clock["t"] = m.clock.to_sec()

    def on_status(i):
        def cb(m):
            with lock:
                status[i] = m
        return cb

    evre = re.compile(r"^\S+ t=([-+0-9.eE]+) (.*)$", re.S)

    def on_event(i):
        def cb(m):
            # the sequencer node's texts are "<robot> t=<sim time> <text>": the executive's own time
            mm = evre.match(m.data)
            with lock:
                if mm:
                    events.append((float(mm.group(1)), names[i], mm.group(2)))
                else:
                    events.append((clock["t"], names[i], m.data))
        return cb

    rospy.init_node("amigo_graph_monitor", anonymous=True, disable_signals=True)
    subs = [rospy.Subscriber("/clock", Clock, on_clock, queue_size=10)]
    for i in range(n):
        ns = "/amigo_%d" % (i + 1)
        subs.append(rospy.Subscriber(ns + "/robot_status", RobotStatus, on_status(i), queue_size=50))
        subs.append(rospy.Subscriber(ns + "/events", String, on_event(i), queue_size=1000))

    wall0 = time.time()
    sim0 = None
    reason = "wall_max"
    last_print = 0.0
    while True:
        time.sleep(0.2)
        now = time.time()
        with lock:
            t = clock["t"]
            st = list(status)
        if sim0 is None and t > 0:
            sim0 = (t, now)
        # finished: route done, SAFE, or idle with no site left (every site dropped: the sequencer goes
        # to DONE only after a hop, sequencer.h)
        finished = [s is not None and (s.route_done or s.mode in (RobotStatus.MODE_DONE, RobotStatus.MODE_SAFE) or
                                       (s.mode == RobotStatus.MODE_IDLE and s.site_index >= s.sites_planned))
                    for s in st]
        active = sum(1 for s, f in zip(st, finished) if s is not None and not f)
        hops = sum(s.hops for s in st if s is not None)
        if a.progress_s > 0 and now - last_print >= a.progress_s:
            rtf = (t - sim0[0]) / max(now - sim0[1], 1e-9) if sim0 else 0.0
            sys.stderr.write("\r[run] sim %8.0f s | hops %3d | robots active %d/%d | reporting %d/%d | %6.1fx real time   "
                             % (t, hops, active, n, sum(s is not None for s in st), n, rtf))
            sys.stderr.flush()
            last_print = now
        if all(finished):
            reason = "all_routes_done"
            break
        if t >= t_max:
            reason = "t_max"
            break
        if now - wall0 >= a.wall_max:
            reason = "wall_max"
            break
        if rospy.is_shutdown():
            reason = "ros_shutdown"
            break
    if a.progress_s > 0:
        sys.stderr.write("\n")
    time.sleep(0.5)  # the last status / events in flight
    wall = time.time() - wall0
    with lock:
        t = clock["t"]
        st = list(status)
        ev = list(events)
    for s in subs:
        s.unregister()
    if all(s is None for s in st):
        sys.stderr.write("graph_monitor.py: no robot_status received from any robot\n")
        return 3
    out_robots = []
    for i in range(n):
        s = st[i]
        if s is None:
            out_robots.append({"name": names[i], "sites_planned": len((robots_sc[i] if i < len(robots_sc) else {}).get("sites_m") or []),
                               "sites_reached": 0, "hops": 0, "landing_errors_m": [], "propellant_kg": 0.0,
                               "uprighting_events": 0, "reported": False})
            continue
        out_robots.append({
            "name": names[i],
            "sites_planned": int(s.sites_planned),
            "sites_reached": int(s.sites_reached),
            "hops": int(s.hops),
            "landing_errors_m": [round(float(e), 3) for e in s.landing_errors_m],
            "propellant_kg": round(max(0.0, prop0 - float(s.propellant_kg)), 7),
            "uprighting_events": int(s.uprighting_events),
            "bounces": int(s.bounces),
            "final_mode": s.mode_name,
            "reported": True,
        })
    sim_s = t
    summary = {
        "scenario": sc.get("name") or os.path.splitext(os.path.basename(a.scenario))[0],
        "sim_time_s": round(sim_s, 3),
        "wall_time_s": round(wall, 3),
        "realtime_factor": round(sim_s / wall, 1) if wall > 0 else None,
        "robots": out_robots,
        "source": "ros_graph",
        "stop_reason": reason,
    }
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
        f.write("\n")
    with open(os.path.join(a.out, "events.log"), "w") as f:
        for (te, name, text) in sorted(ev, key=lambda e: e[0]):
            f.write("%.1f %s %s\n" % (te, name, text))
    reached = sum(r["sites_reached"] for r in out_robots)
    planned = sum(r["sites_planned"] for r in out_robots)
    sys.stderr.write("[run] %s: %d/%d sites, %d hops, %.0f s simulated in %.0f s wall (%.1fx)\n"
                     % (reason, reached, planned, sum(r["hops"] for r in out_robots), sim_s, wall,
                        summary["realtime_factor"] or 0.0))
    return 0


if __name__ == "__main__":
    sys.exit(main())
