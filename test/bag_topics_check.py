#!/usr/bin/python3
"""docs/ros_api.md against a batch run's bag (tools/run2bag.py) and what rostopic saw during its playback.

Usage: test/bag_topics_check.py docs  ROS_API.md RUN.bag           static checks; prints the topic plan
       test/bag_topics_check.py live  ROS_API.md RUN.bag OUTDIR    after test/bag_topics.sh's playback:
                                                                   OUTDIR/echo_<n>.txt, hz_<n>.txt
Static (the docs cannot drift from the bag): the "bag-topics" table (between the bag-topics:begin/end
markers) lists exactly the bag's topics (`<i>` = the robot index), each with the bag's type and latching;
each row's type equals the type of the same topic in the per-robot / global topic tables above it; every
topic matches the documented `rosbag record -e` expression (so `./amigo run --ros` records it too).
Live: `rostopic echo -n 1 --noarr` printed one message ("---") of every bag topic; `rostopic hz` of each
periodic topic (rate "LO-HI Hz") printed an average rate inside the documented [LO, HI] and within 10 % of
the bag's own mean rate over the same messages (its last print's window of N intervals = the bag's first
N + 1 messages: N / (stamp[N] - stamp[0])), over >= 20 intervals. rostopic hz takes each message's time
from the sim clock when its callback runs (use_sim_time; `rosbag play --clock --hz 1000 -r 200`: a clock
tick is 0.2 s sim), so its span is off by the lag of the first callback behind the last: up to ~1 s wall
on a loaded 2-core machine = 200 s sim = 4.7 % of the bag's 4216 s, plus 2 ticks; hence 10 % (measured:
0.3 % and 6 % at -r 400 under a load average of 20).
Prints one line per check; exit 1 on a failure.
"""
import os
import re
import sys

import rosbag

mode, doc_path, bag_path = sys.argv[1:4]
outdir = sys.argv[4] if len(sys.argv) > 4 else None
npass, nfail = 0, 0


def check(ok, what):
    global npass, nfail
    if ok:
        npass += 1
        print("ok   %s" % what)
    else:
        nfail += 1
        print("FAIL %s" % what)


doc = open(doc_path).read()
m = re.search(r"<!-- bag-topics:begin.*?-->\n(.*?)<!-- bag-topics:end -->", doc, re.S)
if not m:
    sys.exit("bag_topics_check: %s has no bag-topics table" % doc_path)


def cells(line):
    return [c.strip().strip("`").strip() for c in line.strip().strip("|").split("|")]


rows = [cells(x) for x in m.group(1).splitlines() if x.startswith("| ") and not x.startswith("| topic") and "---" not in x]
table = {r[0]: {"type": r[1], "latched": r[2] == "yes", "rate": r[3]} for r in rows}


def doc_rx(topic):
    return re.compile("^" + re.escape(topic).replace(re.escape("<i>"), r"\d+") + "$")


with rosbag.Bag(bag_path) as bag:
    info = bag.get_type_and_topic_info().topics
    latched = {}
    stamps = {}
    for topic, msg, t, h in bag.read_messages(return_connection_header=True):
        latched.setdefault(topic, h.get("latching") in (b"1", "1"))
        stamps.setdefault(topic, []).append(t.to_sec())


def row_of(topic):
    for k in table:
        if doc_rx(k).match(topic):
            return k
    return None


if mode == "docs":
    check(len(table) >= 5, "the bag-topics table has %d rows" % len(table))
    for topic, ti in sorted(info.items()):
        k = row_of(topic)
        check(k is not None, "bag topic %s is in the docs table (%s)" % (topic, k))
        if k is None:
            continue
        check(table[k]["type"] == ti.msg_type, "%s type: docs %s, bag %s" % (topic, table[k]["type"], ti.msg_type))
        check(table[k]["latched"] == latched[topic], "%s latched: docs %s, bag %s" % (topic, table[k]["latched"], latched[topic]))
    for k in table:
        check(any(doc_rx(k).match(t) for t in info), "docs row %s is in the bag" % k)
    # the main topic tables: per-robot rows name `odom` (relative), global rows `/clock`
    main = doc[: m.start()]
    per_robot = main.split("## Per-robot topics", 1)[1].split("\n## ", 1)[0] if "## Per-robot topics" in main else ""
    glob_t = main.split("## Global topics", 1)[1].split("\n## ", 1)[0] if "## Global topics" in main else ""
    main_types = {}
    for sec, prefix in ((per_robot, "/amigo_<i>/"), (glob_t, "")):
        for line in sec.splitlines():
            if line.startswith("| `"):
                c = cells(line)
                name = re.sub(r"\s*\*flows\*|\s*\(latched\)|\s*\(service\)", "", c[0]).strip().strip("`")
                main_types[prefix + name] = c[1]
    for k, r in table.items():
        check(main_types.get(k) == r["type"], "%s: main table type %s = bag table type %s" % (k, main_types.get(k), r["type"]))
    rx = re.search(r"rosbag record -O run\.bag -e '([^']+)'", doc)
    check(rx is not None, "the documented rosbag record expression found")
    if rx:
        e = re.compile(rx.group(1))
        for topic in sorted(info):
            check(e.fullmatch(topic) is not None, "%s matches the documented record expression" % topic)
    # the plan for the live part: one line per topic: name, periodic lo hi
    with open(os.path.join(os.path.dirname(os.path.abspath(bag_path)), "topic_plan.txt"), "w") as f:
        for topic in sorted(info):
            k = row_of(topic)
            rm = re.match(r"([0-9.]+)-([0-9.]+) Hz", table[k]["rate"]) if k else None
            f.write("%s %s\n" % (topic, "%s %s" % rm.groups() if rm else "-"))
elif mode == "live":
    plan = [x.split() for x in open(os.path.join(os.path.dirname(os.path.abspath(bag_path)), "topic_plan.txt"))]
    for n, p in enumerate(plan):
        topic = p[0]
        e = open(os.path.join(outdir, "echo_%d.txt" % n)).read() if os.path.exists(os.path.join(outdir, "echo_%d.txt" % n)) else ""
        check(e.strip().endswith("---") and len(e) > 10, "rostopic echo -n 1 %s: one message (%d chars)" % (topic, len(e)))
        if len(p) == 3:
            lo, hi = float(p[1]), float(p[2])
            hz = open(os.path.join(outdir, "hz_%d.txt" % n)).read() if os.path.exists(os.path.join(outdir, "hz_%d.txt" % n)) else ""
            # each print: "average rate: R" ... "window: N" = the mean over the first N intervals received
            prints = re.findall(r"average rate: ([0-9.]+)\s+min: \S+ max: \S+ std dev: \S+ window: (\d+)", hz)
            st = stamps[topic]
            if prints:
                r, w = float(prints[-1][0]), int(prints[-1][1])
                w = min(w, len(st) - 1)
                ref = w / (st[w] - st[0]) if w > 0 else float("nan")
            else:
                r, w, ref = float("nan"), 0, float("nan")
            check(bool(prints) and w >= 20 and lo <= r <= hi and abs(r - ref) <= 0.10 * ref,
                  "rostopic hz %s: %.4f Hz sim over %d intervals (documented %g-%g Hz; the bag's first %d: %.4f Hz)"
                  % (topic, r, w, lo, hi, w, ref))
else:
    sys.exit("usage: bag_topics_check.py docs|live ROS_API.md RUN.bag [OUTDIR]")
print("bag_topics_check %s: %d passed, %d failed" % (mode, npass, nfail))
sys.exit(1 if nfail else 0)
