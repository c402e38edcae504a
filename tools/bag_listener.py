#!/usr/bin/python3
"""Report from a live replay: subscribe the documented topics while `rosbag play` (or a running graph)
publishes them, write the run directory tools/report.py reads, then run the report generator.

Usage: tools/bag_listener.py --out DIR [--scenario FILE.yaml] [--robots N] [--idle-s S] [--until-s T]
                             [--timeout-s S] [--no-report]

    tools/bag_listener.py --out out/replay --scenario scenarios/bennu_single_hop.yaml --robots 1 &
    rosbag play --clock -k -d 2 --queue 10000 -r 200 out/run/run.bag &
    wait %1; kill %2    # the listener ends by itself; -k: the player's last messages are not lost

Subscribes /asteroid/mesh and /amigo_<i>/{odom, robot_status, hop_plan} (docs/ros_api.md): with
--robots N amigo_1..N at once (nothing missed when it is up before the playback starts: it prints
"bag_listener: listening" on stderr then); without, the robots' topics as they appear on the master
(polled every 0.2 s: start `rosbag play` with `-d 2`). It stops after --idle-s wall seconds without a
message once some arrived (default 3: `rosbag play` ended), at sim time --until-s, on Ctrl-C / SIGINT /
SIGTERM, or with --timeout-s when nothing at all arrived in that time; then it writes DIR with
tools/bag_run.py (the same code `tools/report.py --from-bag` runs on the bag file: both give the same
figures) and runs `tools/report.py DIR` unless --no-report. DIR must not hold another run. Exit 0 on
success, 2 on bad arguments or when no robot message arrived.
Needs rospy (Debian python3-rospy) and the amigo_msgs module (source catkin_ws/devel/setup.bash).
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bag_run  # noqa: E402 (tools/bag_run.py)


def die(msg):
    sys.stderr.write("bag_listener.py: error: %s\n" % msg)
    sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="run directory to write (summary.json, routes.json, CSVs, report.md)")
    ap.add_argument("--scenario", help="scenario YAML: robot names, sites, site tolerance")
    ap.add_argument("--robots", type=int, help="subscribe amigo_1..N at once (default: discover on the master)")
    ap.add_argument("--idle-s", type=float, default=3.0, help="stop after this many wall seconds without a message (default 3)")
    ap.add_argument("--until-s", type=float, help="stop once sim time (message stamps) reaches this")
    ap.add_argument("--timeout-s", type=float, help="give up (exit 2) when no message arrived within this many wall seconds")
    ap.add_argument("--no-report", action="store_true", help="write the run directory only")
    a = ap.parse_args([x for x in sys.argv[1:] if ":=" not in x])  # ROS remappings (__name:=...) are rospy's
    if a.robots is not None and a.robots < 1:
        die("--robots must be >= 1")
    if not (a.idle_s > 0):
        die("--idle-s must be > 0")
    try:
        bag_run.refuse_foreign_dir(a.out)
        sc = bag_run.load_scenario(a.scenario)
    except (OSError, ValueError) as e:
        die(str(e))
    try:
        import rospy
        from amigo_msgs.msg import HopPlan, RobotStatus
        from nav_msgs.msg import Odometry
        from visualization_msgs.msg import Marker
    except ImportError as e:
        die("%s (Debian python3-rospy; source catkin_ws/devel/setup.bash for amigo_msgs)" % e)

    br = bag_run.BagRun()
    lock = threading.Lock()
    state = {"last": None, "stop": False}
    subs = {}

    def cb(topic):
        def f(msg):
            with lock:
                br.add(topic, msg)
                state["last"] = time.monotonic()
        return f

    def sub(topic, typ):
        if topic not in subs:
            # queue_size None: unbounded (a fast replay must not drop a transition); big buffer for the mesh
            subs[topic] = rospy.Subscriber(topic, typ, cb(topic), queue_size=None, buff_size=1 << 24, tcp_nodelay=True)

    types = {"odom": Odometry, "robot_status": RobotStatus, "hop_plan": HopPlan}

    def sub_robot(ns):
        for what, typ in types.items():
            sub("/%s/%s" % (ns, what), typ)

    rospy.init_node("amigo_bag_listener", anonymous=True, disable_signals=True)

    def on_signal(signum, frame):
        state["stop"] = True
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    # not /clock: `rosbag play -k` keeps publishing it after the end (the idle stop would never come)
    sub("/asteroid/mesh", Marker)
    if a.robots:
        for i in range(a.robots):
            sub_robot("amigo_%d" % (i + 1))
    rx = re.compile(r"^/(amigo_\d+)/(odom|robot_status|hop_plan)$")
    sys.stderr.write("bag_listener: listening (%s)\n" % ("amigo_1..%d" % a.robots if a.robots else "discovering robots"))
    sys.stderr.flush()
    next_poll = 0.0
    t_start = time.monotonic()
    while not state["stop"] and not rospy.is_shutdown():
        now = time.monotonic()
        if not a.robots and now >= next_poll:
            next_poll = now + 0.2
            try:
                for t, _ in rospy.get_published_topics():
                    m = rx.match(t)
                    if m:
                        sub_robot(m.group(1))
            except Exception:  # master gone: keep what we have
                pass
        with lock:
            last, t_last = state["last"], br.t_last
        if last is not None and now - last > a.idle_s:
            break
        if last is None and a.timeout_s is not None and now - t_start > a.timeout_s:
            break
        if a.until_s is not None and t_last is not None and t_last >= a.until_s:
            break
        time.sleep(0.05)
    for s in subs.values():
        s.unregister()
    with lock:
        if not br.robots():
            die("no robot topic received (is the playback running on this ROS_MASTER_URI?)")
        if br.mesh is None:
            sys.stderr.write("bag_listener: warning: no /asteroid/mesh received: landing errors from the CoM, "
                             "not the surface point under it\n")
        summary = br.write(a.out, sc, a.scenario)
    rospy.signal_shutdown("done")
    n = sum(v for k, v in summary["messages"].items() if k.endswith("/odom"))
    sys.stderr.write("bag_listener: %d robots, %d odom messages, %.0f s sim -> %s\n" % (
        len(summary["robots"]), n, summary["sim_time_s"], a.out))
    if not a.no_report:
        r = subprocess.run([sys.executable, os.path.join(HERE, "report.py"), a.out], stdout=subprocess.DEVNULL)
        if r.returncode != 0:
            die("report.py %s failed" % a.out)
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
