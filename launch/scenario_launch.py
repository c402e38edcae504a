#!/usr/bin/env python3
"""Scenario YAML (scenarios/*.yaml, the MISSION engineer's format) -> a roslaunch file for the ROS graph.

Called by launch/swarm.launch at parse time (a <param command=...> runs before the <include> that reads
the generated file):

    scenario_launch.py SCENARIO.yaml OUT.launch [--body NAME] [--real-time-factor X] [--dwell-s S]

writes OUT.launch (world.launch + robot.launch per robot), OUT-initial.yaml (start states), OUT-world.yaml
(dynamics overrides) and OUT-<robot>.yaml (per-robot overrides: route, dwell, actuators) next to it and
prints OUT.launch. Mapping (documented in docs/ros_api.md):
  robots[i]            -> namespace amigo_<i+1> (the graph's naming convention; `name` kept in ~scenario_name)
  robots[i].start_m    -> ~initial/amigo_<i+1>/surface_site_m (upright at rest, config/scenario_graph.yaml clearance)
  config/scenario_graph.yaml planner_cone_half_angle_rad -> hop_planner/planner/cone_half_angle_rad
  robots[i].sites_m    -> /amigo_<i+1>/sequencer/route/sites_m
  body.name            -> the bodies.h name used by every node (--body overrides, e.g. itokawa_1622);
                          the scenario's shape/gravity_shape files are the batch runner's (the graph uses
                          the bodies.h mesh for gravity and contact)
  params.dwell_s       -> sequencer/science_dwell_s
  params.thrust_n, isp_s, propellant_kg -> actuators/* of the bridge, controller, planner, sequencer, dynamics
  params.K_*, C_*, mu  -> the dynamics node's contact/*
Other keys (gains_file, integrator steps, dispersions, ...) are the batch runner's and are ignored here.
Python 3 stdlib + python3-yaml only.
"""
import argparse
import os
import sys
from xml.sax.saxutils import quoteattr

import yaml

CONTACT_KEYS = ("K_cube_npm", "C_cube_nspm", "K_sphere_npm", "C_sphere_nspm", "mu")
ACTUATOR_KEYS = ("thrust_n", "isp_s", "propellant_kg")


def fail(msg):
    sys.stderr.write("scenario_launch.py: %s\n" % msg)
    sys.exit(2)


def vec3(v, what):
    if not isinstance(v, (list, tuple)) or len(v) != 3 or not all(isinstance(x, (int, float)) for x in v):
        fail("%s must be [x, y, z] (numbers)" % what)
    return [float(x) for x in v]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--body", default="", help="bodies.h name instead of the scenario's body.name")
    ap.add_argument("--real-time-factor", type=float, default=50.0)
    ap.add_argument("--dwell-s", default="", help="override params.dwell_s (empty: the scenario's)")
    ap.add_argument("--graph-config", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config",
                                                           "scenario_graph.yaml"), help="the graph's choices (config/scenario_graph.yaml)")
    ap.add_argument("--max-robots", type=int, default=0, help="only the first N robots (0 = all)")
    a = ap.parse_args()
    try:
        with open(a.scenario) as f:
            sc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        fail("cannot read %s: %s" % (a.scenario, e))
    if not isinstance(sc, dict):
        fail("%s: not a mapping" % a.scenario)
    body = a.body or ((sc.get("body") or {}).get("name") if isinstance(sc.get("body"), dict) else sc.get("body"))
    if not body:
        fail("%s: body.name missing" % a.scenario)
    robots = sc.get("robots")
    if not isinstance(robots, list) or not robots:
        fail("%s: robots must be a non-empty list" % a.scenario)
    if a.max_robots > 0:
        robots = robots[: a.max_robots]
    params = sc.get("params") or {}
    try:
        with open(a.graph_config) as f:
            gc = yaml.safe_load(f)
        cone = float(gc["planner_cone_half_angle_rad"])
        clearance = float(gc["start_clearance_m"])
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as e:
        fail("graph config %s: %s" % (a.graph_config, e))
    base = a.out[:-len(".launch")] if a.out.endswith(".launch") else a.out
    d = os.path.dirname(os.path.abspath(a.out))
    os.makedirs(d, exist_ok=True)

    act = {k: float(params[k]) for k in ACTUATOR_KEYS if k in params}
    initial = {}
    for i, r in enumerate(robots):
        if not isinstance(r, dict):
            fail("robots[%d] must be a mapping" % i)
        ns = "amigo_%d" % (i + 1)
        start = vec3(r.get("start_m"), "robots[%d].start_m" % i)
        initial[ns] = {"surface_site_m": start, "clearance_m": clearance, "wheel_speed_radps": 0.0}
        sites = r.get("sites_m")
        if not isinstance(sites, list) or not sites:
            fail("robots[%d].sites_m must be a non-empty list" % i)
        seq = {"scenario_name": str(r.get("name", ns)),
               "route": {"sites_m": [vec3(s, "robots[%d].sites_m[%d]" % (i, j)) for j, s in enumerate(sites)]}}
        dwell = float(a.dwell_s) if a.dwell_s != "" else params.get("dwell_s")
        if dwell is not None:
            seq["sequencer"] = {"science_dwell_s": float(dwell)}
        over = {"sequencer": seq, "hop_planner": {"planner": {"cone_half_angle_rad": cone}}}
        if act:
            seq["actuators"] = dict(act)
            over["actuator_bridge"] = dict(act)
            over["attitude_controller"] = {"actuators": dict(act)}
            over["hop_planner"]["actuators"] = dict(act)
        with open("%s-%s.yaml" % (base, ns), "w") as f:
            yaml.safe_dump(over, f, default_flow_style=None)
    with open(base + "-initial.yaml", "w") as f:
        yaml.safe_dump({"initial": initial}, f, default_flow_style=None)
    world = {}
    contact = {k: float(params[k]) for k in CONTACT_KEYS if k in params}
    if contact:
        world["contact"] = contact
    if act:
        world["actuators"] = {k: v for k, v in act.items() if k != "propellant_kg"}
    with open(base + "-world.yaml", "w") as f:
        yaml.safe_dump(world or {"scenario": str(sc.get("scenario", ""))}, f, default_flow_style=None)

    q = quoteattr
    lines = ['<?xml version="1.0"?>',
             "<!-- generated by launch/scenario_launch.py from %s: do not edit -->" % os.path.abspath(a.scenario).replace("--", "- -"),
             "<launch>",
             '  <param name="/amigo/scenario" value=%s/>' % q(str(sc.get("scenario", os.path.basename(a.scenario)))),
             '  <include file="$(find amigo)/launch/world.launch">',
             '    <arg name="n_robots" value="%d"/>' % len(robots),
             '    <arg name="body" value=%s/>' % q(body),
             '    <arg name="real_time_factor" value="%g"/>' % a.real_time_factor,
             '    <arg name="initial_states" value=%s/>' % q(base + "-initial.yaml"),
             '    <arg name="extra_params" value=%s/>' % q(base + "-world.yaml"),
             "  </include>"]
    for i in range(len(robots)):
        ns = "amigo_%d" % (i + 1)
        lines += ['  <include file="$(find amigo)/launch/robot.launch">',
                  '    <arg name="robot" value="%s"/>' % ns,
                  '    <arg name="body" value=%s/>' % q(body),
                  '    <arg name="overrides" value=%s/>' % q("%s-%s.yaml" % (base, ns)),
                  "  </include>"]
    lines.append("</launch>")
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    sys.stdout.write(a.out)


if __name__ == "__main__":
    main()
