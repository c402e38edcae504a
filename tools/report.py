#!/usr/bin/python3
"""AMIGO mission report: turn a run directory into report.md with PNG plots.

Usage: tools/report.py RUN_DIR [--bag FILE.bag] [--out DIR]
       tools/report.py --from-bag FILE.bag --out DIR [--scenario FILE.yaml]

RUN_DIR holds what `amigo_sim` (the batch runner) writes: summary.json, routes.json, <robot>.csv time
histories (t_s, x_m, ..., qe_x..qe_w = attitude relative to the current target frame, mode, hop,
contact), events.log, and for a Monte Carlo campaign montecarlo.json and runs.csv. The CSVs are
preferred when present (their mode / hop columns give the per-hop attitude plots); only without them
(a graph run) the robot tracks come from the bag's nav_msgs/Odometry topics (--bag, or a *.bag in
RUN_DIR; rosbag's Python API, Debian python3-rosbag; /amigo_<i>/odom -> the i-th robot of routes.json).

--from-bag: the run directory is first rebuilt from the bag's documented topics alone (/asteroid/mesh,
/<robot>/odom, robot_status, hop_plan; tools/bag_run.py, the same code tools/bag_listener.py runs on a live
`rosbag play`) into DIR (summary.json with "source": "rosbag", routes.json, mesh.obj, <robot>.csv), then
reported as any run directory. --scenario gives the robots' names and sites (else the graph names and the
planned targets). DIR must not hold another run (a summary.json not written this way is refused).

Plots: trajectories over the asteroid (mesh projected on its x-y plane, and a zoom on each robot's
area in its local east/north plane), each hop's attitude error quaternion and angular velocity (like
the paper's Figures 11-12), propellant per robot, landing errors. Only the standard library, numpy and
matplotlib (Debian python3-matplotlib).
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"]


def load_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(head):
        vals = [r[j] for r in body]
        try:
            cols[name] = np.array([float(v) for v in vals])
        except ValueError:
            cols[name] = np.array(vals)
    return cols


def load_obj(path, units):
    """Vertices (m) and zero-based faces of an OBJ / PDS v-f file."""
    scale = 1000.0 if units == "km" else 1.0
    v, f = [], []
    with open(path) as fh:
        for line in fh:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                v.append([float(p[1]), float(p[2]), float(p[3])])
            elif p[0] == "f":
                f.append([int(x.split("/")[0]) - 1 for x in p[1:4]])
    return np.array(v) * scale, np.array(f, dtype=int)


def read_bag(path):
    """{topic: dict(t, x, y, z, qx..qw)} from every nav_msgs/Odometry topic of a bag."""
    import rosbag  # python3-rosbag

    out = {}
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info()
        topics = [t for t, i in info.topics.items() if i.msg_type == "nav_msgs/Odometry"]
        for topic, msg, stamp in bag.read_messages(topics=topics):
            d = out.setdefault(topic, {k: [] for k in ("t_s", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw")})
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            d["t_s"].append(msg.header.stamp.to_sec())
            d["x_m"].append(p.x)
            d["y_m"].append(p.y)
            d["z_m"].append(p.z)
            for k, val in zip(("qx", "qy", "qz", "qw"), (q.x, q.y, q.z, q.w)):
                d[k].append(val)
    return {k: {c: np.array(v) for c, v in d.items()} for k, d in out.items()}


def shade(verts, faces, light=(0.3, 0.3, 1.0)):
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1)[:, None] + 1e-30
    lv = np.array(light) / np.linalg.norm(light)
    return n, np.clip(n @ lv, 0.0, 1.0)


def plot_global(verts, faces, tracks, routes, path):
    n, lum = shade(verts, faces)
    up = n[:, 2] > 0.0  # faces seen from +z
    tri = verts[faces[up]][:, :, :2]
    order = np.argsort(verts[faces[up]][:, :, 2].mean(axis=1))
    fig, ax = plt.subplots(figsize=(11, 6.5))
    pc = PolyCollection(tri[order], facecolors=plt.cm.gray(0.25 + 0.6 * lum[up][order]), edgecolors="none")
    ax.add_collection(pc)
    for i, (name, tr) in enumerate(tracks.items()):
        col = COLORS[i % len(COLORS)]
        ax.plot(tr["x_m"], tr["y_m"], "-", color=col, lw=1.6, label=name)
        ax.plot(tr["x_m"][:1], tr["y_m"][:1], "o", color=col, ms=7, mec="k")
    for i, r in enumerate(routes):
        col = COLORS[i % len(COLORS)]
        s = np.array(r["sites_m"]) if r["sites_m"] else np.zeros((0, 3))
        if len(s):
            ax.plot(s[:, 0], s[:, 1], "*", color=col, ms=13, mec="k", mew=0.6)
    ax.set_xlim(verts[:, 0].min() - 10, verts[:, 0].max() + 10)
    ax.set_ylim(verts[:, 1].min() - 10, verts[:, 1].max() + 10)
    ax.set_aspect("equal")
    ax.set_xlabel("x asteroid_fixed [m]")
    ax.set_ylabel("y asteroid_fixed [m]")
    ax.set_title("Robot tracks over the asteroid (seen from +z; o start, * science sites)")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def local_frame(p):
    """east/north/up at point p (up = radial)."""
    up = p / np.linalg.norm(p)
    east = np.cross([0.0, 0.0, 1.0], up)
    if np.linalg.norm(east) < 1e-6:
        east = np.array([1.0, 0.0, 0.0])
    east /= np.linalg.norm(east)
    north = np.cross(up, east)
    return east, north, up


def plot_zoom(verts, faces, tracks, routes, path):
    k = len(routes)
    if k == 0:
        return False
    ncol = min(k, 2)
    nrow = int(math.ceil(k / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(6.2 * ncol, 5.4 * nrow), squeeze=False)
    n, lum = shade(verts, faces)
    cent = verts[faces].mean(axis=1)
    for i, r in enumerate(routes):
        ax = axes[i // ncol][i % ncol]
        name = r["name"]
        tr = tracks.get(name)
        pts = [np.array(r["start_m"])] + [np.array(s) for s in r["sites_m"]]
        if tr is not None:
            pts += [np.array([tr["x_m"][j], tr["y_m"][j], tr["z_m"][j]]) for j in range(0, len(tr["x_m"]), 10)]
        pts = np.array(pts)
        c0 = pts.mean(axis=0)
        e, nn, u = local_frame(c0)
        span = max(15.0, 0.6 * np.max(np.linalg.norm(pts - c0, axis=1)) + 8.0)
        sel = (np.linalg.norm(cent - c0, axis=1) < 2.0 * span) & (n @ u > 0.0)
        P = verts[faces[sel]] - c0
        tri = np.stack([P @ e, P @ nn], axis=-1)
        h = (P @ u).mean(axis=1)
        order = np.argsort(h)
        pc = PolyCollection(tri[order], array=h[order], cmap="terrain", edgecolors="none", alpha=0.85)
        ax.add_collection(pc)
        cb = fig.colorbar(pc, ax=ax, shrink=0.8)
        cb.set_label("height along the local vertical [m]")
        col = COLORS[i % len(COLORS)]
        if tr is not None:
            X = np.stack([tr["x_m"], tr["y_m"], tr["z_m"]], axis=1) - c0
            ax.plot(X @ e, X @ nn, "-", color=col, lw=1.8, label="flown track")
        s0 = np.array(r["start_m"]) - c0
        ax.plot(s0 @ e, s0 @ nn, "o", color="w", mec="k", ms=8, label="start")
        for j, s in enumerate(r["sites_m"]):
            sv = np.array(s) - c0
            ax.plot(sv @ e, sv @ nn, "*", color="yellow", mec="k", ms=15, label="site" if j == 0 else None)
            ax.annotate(str(j + 1), (sv @ e, sv @ nn), xytext=(6, 6), textcoords="offset points", fontsize=10,
                        fontweight="bold")
        ax.set_xlim(-span, span)
        ax.set_ylim(-span, span)
        ax.set_aspect("equal")
        ax.set_xlabel("east [m]")
        ax.set_ylabel("north [m]")
        ax.set_title("%s: local map" % name)
        ax.legend(loc="lower left", fontsize=8)
    for j in range(k, nrow * ncol):
        axes[j // ncol][j % ncol].axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def hop_segments(tr):
    """(hop number, index array) of the coast of each hop: from the end of the burn to the first contact."""
    segs = []
    if "mode" not in tr or "hop" not in tr:
        return segs
    mode, hop = tr["mode"], tr["hop"].astype(int)
    for h in sorted(set(hop)):
        if h <= 0:
            continue
        idx = np.where((hop == h) & (mode == "coast"))[0]
        if len(idx) == 0:
            continue
        # stop at the first touchdown (contact) of this hop
        td = np.where((hop == h) & ((mode == "touchdown") | (tr.get("contact", np.zeros(len(hop))) > 0)))[0]
        td = td[td > idx[0]]
        if len(td):
            idx = idx[idx < td[0]]
        if len(idx) > 1:
            segs.append((h, idx))
    return segs


def plot_hops(tracks, outdir, max_hops=6):
    files = []
    for i, (name, tr) in enumerate(tracks.items()):
        segs = hop_segments(tr)[:max_hops]
        if not segs:
            continue
        fig, axes = plt.subplots(len(segs), 2, figsize=(12, 3.0 * len(segs)), squeeze=False)
        for row, (h, idx) in enumerate(segs):
            t = tr["t_s"][idx] - tr["t_s"][idx[0]]
            ax = axes[row][0]
            for comp, lab in zip(("qe_x", "qe_y", "qe_z", "qe_w"), ("q1", "q2", "q3", "q4")):
                ax.plot(t, tr[comp][idx], label=lab)
            ax.set_ylabel("q (body vs site frame)")
            ax.set_title("%s hop %d: attitude during the coast" % (name, h))
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, ncol=4)
            ax = axes[row][1]
            for comp, lab in zip(("wx_radps", "wy_radps", "wz_radps"), ("wx", "wy", "wz")):
                ax.plot(t, tr[comp][idx], label=lab)
            ax.set_ylabel("omega rel. asteroid [rad/s]")
            ax.set_title("%s hop %d: angular velocity" % (name, h))
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, ncol=3)
        for ax in axes[-1]:
            ax.set_xlabel("time since the end of the launch burn [s]")
        fig.tight_layout()
        fn = "hops_%s.png" % name
        fig.savefig(os.path.join(outdir, fn), dpi=95)
        plt.close(fig)
        files.append((name, fn))
    return files


def plot_propellant(tracks, summary, path):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.2))
    for i, (name, tr) in enumerate(tracks.items()):
        if "propellant_kg" in tr:
            a1.plot(tr["t_s"] / 3600.0, 1e3 * tr["propellant_kg"], color=COLORS[i % len(COLORS)], label=name)
    a1.set_xlabel("sim time [h]")
    a1.set_ylabel("propellant used [g]")
    a1.set_title("Propellant per robot")
    a1.grid(alpha=0.3)
    a1.legend()
    robots = summary.get("robots", [])
    names = [r["name"] for r in robots]
    a2.bar(names, [1e3 * r["propellant_kg"] for r in robots], color=COLORS[: len(names)])
    a2.set_ylabel("propellant used [g]")
    a2.set_title("Total per robot")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_landing(summary, path):
    robots = summary.get("robots", [])
    fig, ax = plt.subplots(figsize=(8, 4.2))
    anyv = False
    for i, r in enumerate(robots):
        e = r.get("landing_errors_m", [])
        if e:
            anyv = True
            ax.plot(np.arange(1, len(e) + 1), e, "o-", color=COLORS[i % len(COLORS)], label=r["name"])
    ax.set_xlabel("landing (hop) number")
    ax.set_ylabel("rest point to aim point [m]")
    ax.set_title("Landing errors" + ("" if anyv else " (no landing completed)"))
    ax.grid(alpha=0.3)
    if anyv:
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_mc(runs_csv, path):
    r = load_csv(runs_csv)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    a1.hist(r["max_landing_error_m"], bins=15, color="#1f77b4")
    a1.set_xlabel("largest landing error in the run [m]")
    a1.set_ylabel("runs")
    a1.set_title("Monte Carlo: landing error")
    a2.hist(1e3 * r["propellant_kg"], bins=15, color="#2ca02c")
    a2.set_xlabel("propellant per run (all robots) [g]")
    a2.set_title("Monte Carlo: propellant")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", nargs="?")
    ap.add_argument("--bag", help="rosbag file to take the robot tracks from")
    ap.add_argument("--out", help="output directory (default RUN_DIR)")
    ap.add_argument("--from-bag", metavar="FILE.bag", help="rebuild the run directory (--out DIR) from the bag's topics first")
    ap.add_argument("--scenario", help="with --from-bag: the scenario YAML (robot names, sites, site tolerance)")
    a = ap.parse_args()
    if a.from_bag:
        rd = a.out or a.run_dir
        if not rd:
            ap.error("--from-bag needs --out DIR")
        if not os.path.isfile(a.from_bag):
            sys.exit("report.py: bag '%s' not found" % a.from_bag)
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import bag_run  # noqa: E402 (tools/bag_run.py)
        try:
            bag_run.refuse_foreign_dir(rd)
            sc = bag_run.load_scenario(a.scenario)
            bag_run.from_bag(a.from_bag).write(rd, sc, a.scenario)
        except (OSError, ValueError) as e:
            sys.exit("report.py: %s" % e)
        a.bag = None
    elif not a.run_dir:
        ap.error("RUN_DIR is required (or --from-bag FILE.bag --out DIR)")
    else:
        rd = a.run_dir
    out = a.out or rd
    os.makedirs(out, exist_ok=True)
    sp = os.path.join(rd, "summary.json")
    if not os.path.exists(sp):
        sys.exit("report.py: %s has no summary.json" % rd)
    summary = json.load(open(sp))
    routes_doc = json.load(open(os.path.join(rd, "routes.json"))) if os.path.exists(os.path.join(rd, "routes.json")) else None
    routes = routes_doc["robots"] if routes_doc else []
    tracks = {}
    # the CSVs (batch runner) are richer than a bag (mode / hop / attitude-error columns for the per-hop
    # plots): prefer them; the bag only when RUN_DIR has none (a graph run)
    for r in summary.get("robots", []):
        p = os.path.join(rd, r["name"] + ".csv")
        if os.path.exists(p):
            tracks[r["name"]] = load_csv(p)
    bag = a.bag or next(iter(sorted(glob.glob(os.path.join(rd, "*.bag")))), None)
    if bag and not tracks:
        # the graph names robot i amigo_<i+1>; routes.json / summary.json keep the scenario's names
        names = [r["name"] for r in routes] or [r["name"] for r in summary.get("robots", [])]
        for topic, d in read_bag(bag).items():
            ns = topic.strip("/").split("/")[0]
            m = ns.rsplit("_", 1)
            k = int(m[1]) - 1 if len(m) == 2 and m[1].isdigit() else -1
            tracks[names[k] if 0 <= k < len(names) else ns] = d
    figs = []
    if routes_doc and os.path.exists(routes_doc["shape"]):
        verts, faces = load_obj(routes_doc["shape"], routes_doc.get("units", "km"))
        plot_global(verts, faces, tracks, routes, os.path.join(out, "trajectories.png"))
        figs.append(("Trajectories over %s" % routes_doc.get("body", "the asteroid"), "trajectories.png"))
        if plot_zoom(verts, faces, tracks, routes, os.path.join(out, "trajectories_local.png")):
            figs.append(("Each robot's area (local east/north plane, terrain height in colour)", "trajectories_local.png"))
    hop_figs = plot_hops(tracks, out)
    plot_propellant(tracks, summary, os.path.join(out, "propellant.png"))
    plot_landing(summary, os.path.join(out, "landing_errors.png"))
    mc = None
    if os.path.exists(os.path.join(rd, "montecarlo.json")):
        mc = json.load(open(os.path.join(rd, "montecarlo.json")))
        plot_mc(os.path.join(rd, "runs.csv"), os.path.join(out, "montecarlo.png"))

    L = []
    L.append("# AMIGO mission report: %s\n" % summary.get("scenario", "?"))
    if summary.get("source") == "rosbag":
        L.append("Rebuilt from the recorded ROS topics (tools/bag_run.py): %.0f s (%.2f h) of sim time.\n" % (
            summary["sim_time_s"], summary["sim_time_s"] / 3600.0))
    else:
        L.append("Simulated %.0f s (%.2f h) in %.1f s of wall time: %.0fx real time.\n" % (
            summary["sim_time_s"], summary["sim_time_s"] / 3600.0, summary["wall_time_s"], summary["realtime_factor"]))
    if routes_doc and routes_doc.get("source") != "rosbag":
        L.append("Body %s; thrust %.0f uN per nozzle, Isp %.0f s (assumed), lockstep step %.2f s, seed %s; a site is "
                 "reached when the robot rests upright within %.1f m of it.\n" % (
                     routes_doc.get("body", "?"), 1e6 * routes_doc.get("thrust_n", float("nan")),
                     routes_doc.get("isp_s", float("nan")), routes_doc.get("dt_s", float("nan")),
                     routes_doc.get("seed", "?"), routes_doc.get("site_tolerance_m", float("nan"))))
    L.append("| robot | sites reached / planned | hops | landing errors [m] | propellant [g] | up-righting events |")
    L.append("|---|---|---|---|---|---|")
    for r in summary.get("robots", []):
        errs = ", ".join("%.2f" % e for e in r["landing_errors_m"]) or "-"
        L.append("| %s | %d / %d | %d | %s | %.3f | %d |" % (r["name"], r["sites_reached"], r["sites_planned"], r["hops"],
                                                          errs, 1e3 * r["propellant_kg"], r["uprighting_events"]))
    if "tracking" in summary:
        t = summary["tracking"]
        L.append("\n**Mothership tracking** (EKF on bearing + range, line of sight on the mesh): RMS position error "
                 "%s m, robot visible %s of the epochs." % (t.get("rms_position_error_m"),
                                                             "%.0f %%" % (100 * t["visible_fraction"]) if t.get("visible_fraction") is not None else "?"))
    if "link" in summary:
        k = summary["link"]
        L.append("\n**Link** (modelled traffic against the 256 kbit/s budget): max %.0f bytes/s per robot, %d lost commands." % (
            k["max_bytes_per_s_per_robot"], k["lost_commands"]))
    L.append("")
    for title, fn in figs:
        L.append("## %s\n\n![%s](%s)\n" % (title, title, fn))
    if hop_figs:
        L.append("## Attitude during each hop (cf. the paper's Figures 11-12)\n")
        L.append("Quaternion of the body relative to its current attitude target (identity = on target: the landing "
                 "attitude after the launch burn, the local vertical after the braking hover, where the target steps) "
                 "and body rate relative to the asteroid, from the end of the launch burn to the first contact.\n")
        for name, fn in hop_figs:
            L.append("![%s](%s)\n" % (name, fn))
    L.append("## Propellant\n\n![propellant](propellant.png)\n")
    L.append("## Landing errors\n\n![landing errors](landing_errors.png)\n")
    if mc:
        L.append("## Monte Carlo (%d runs)\n" % mc["runs"])
        L.append("Runs in which every robot reached every site: %.1f %%; sites reached %.1f %% of those planned; landing error mean %.2f m / 95 %% %.2f m over %d landings, propellant per robot "
                 "mean %.3f g / 95 %% %.3f g. Dispersions: %s.\n" % (
                     100 * mc["success_rate"], 100 * mc.get("sites_reached_fraction", float("nan")), mc["landing_error_mean_m"], mc["landing_error_p95_m"], mc["n_landings"],
                     1e3 * mc["propellant_mean_kg"], 1e3 * mc["propellant_p95_kg"], json.dumps(mc["dispersions"])))
        L.append("![monte carlo](montecarlo.png)\n")
    ev = os.path.join(rd, "events.log")
    if os.path.exists(ev):
        lines = open(ev).read().splitlines()
        keep = [x for x in lines if ("launched" in x or "reached" in x or "missed" in x or "fault" in x or "failed" in x
                                     or "upright" in x or "dropped" in x or "time limit" in x)]
        L.append("## Key events (%d of %d lines of events.log)\n\n```" % (min(len(keep), 60), len(lines)))
        L.extend(keep[:60])
        L.append("```\n")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    print(os.path.join(out, "report.md"))


if __name__ == "__main__":
    main()
