#!/usr/bin/env python3
"""Scenario YAML (scenarios/*.yaml, the MISSION engineer's format) -> a roslaunch file for the ROS graph.

Called by launch/swarm.launch at parse time (a <param command=...> runs before the <include> that reads
the generated file):

    scenario_launch.py SCENARIO.yaml OUT.launch [--body NAME] [--real-time-factor X] [--dwell-s S]

writes OUT.launch (world.launch + robot.launch per robot), OUT-initial.yaml (start states), OUT-world.yaml
(dynamics overrides) and OUT-<robot>.yaml (per-robot overrides: route, dwell, actuators) next to it and
prints OUT.launch. Mapping (documented in docs/ros_api.md), so that the graph flies the scenario the batch
runner (./amigo sim) flies, with the same on-board executive (amigo_gnc hopexec.h) in each sequencer:
  robots[i]            -> namespace amigo_<i+1> (the graph's naming convention; `name` kept in ~scenario_name)
  robots[i].start_m    -> ~initial/amigo_<i+1>/surface_site_m (upright at rest, config/scenario_graph.yaml
                          start_clearance_m: 5 mm as the batch runner)
  robots[i].sites_m    -> /amigo_<i+1>/sequencer/route/sites_m
  body.name            -> the bodies.h name used by every node (--body overrides, e.g. itokawa_1622):
                          the dynamics' gravity and contact, the sequencer's shape model
  body.gravity_shape   -> ignored by default: the sequencers plan on the mesh the dynamics node flies
                          (gravity_body = body); --gravity-from-scenario maps it (BODY_FILES) instead
  params.dt_s          -> sequencer hopexec/dt_s, attitude_controller dt_s (ASMC), the actuators'
                          valve_period_s (bridge, controller, sequencer) and watchdog_timeout_s = max(2, 2 dt)
  params.max_hop_m, cone_rad, escape_fraction, tof_factor, popup_apex_s, site_tolerance_m,
         max_correction_hops, upright_mode, gravity_refresh_m -> sequencer hopexec/*
  params.dwell_s       -> sequencer/science_dwell_s (--dwell-s overrides)
  params.upright_tilt_rad -> sequencer/tilt_max_rad; params.upright_ok_rad (default 0.35) -> sequencer/tilt_ok_rad (as mission.c)
  params.gains_file    -> its keys into the attitude controller (the ASMC gains; dt_s stays params.dt_s)
  params.thrust_n, isp_s, propellant_kg -> actuators/* of the bridge, controller, planner, sequencer, dynamics
  params.K_*, C_*, mu  -> the dynamics node's contact/*
  params.t_max_s       -> /amigo/t_max_s (read by the tools that run the graph: the graph has no end)
  params.navigation    -> only truth (the sequencer plans from odometry); tracking is refused
The batch runner's integrator steps (h_flight_s, h_contact_s), csv_every_s, site_surface_tol_m and the
dispersions have no graph counterpart and are ignored.
Python 3 stdlib + python3-yaml only.
"""
import argparse
import os
import sys
from xml.sax.saxutils import quoteattr

import yaml

CONTACT_KEYS = ("K_cube_npm", "C_cube_nspm", "K_sphere_npm", "C_sphere_nspm", "mu")
ACTUATOR_KEYS = ("thrust_n", "isp_s", "propellant_kg")
# the executive's keys (sequencer ~hopexec/, amigo_hopexec_params) = the scenario's params of the same names
HOPEXEC_KEYS = ("dt_s", "max_hop_m", "cone_rad", "escape_fraction", "tof_factor", "popup_apex_s",
                "site_tolerance_m", "max_correction_hops", "upright_mode", "gravity_refresh_m",
                "hover_height_m", "replan_near_s", "aim_at_hover", "upright_flight_s", "upright_liftoff_max_s",
                "upright_cancel_rad", "upright_align_rad", "upright_cancel_mps", "upright_cancel_reaims",
                "touchdown_attitude_off")
HOPEXEC_INT_KEYS = ("max_correction_hops", "upright_mode", "aim_at_hover", "upright_cancel_reaims",
                    "touchdown_attitude_off")
# bodies.h names of the shipped meshes (src/amigo_dynamics/src/core/bodies.c), to map a scenario's
# body.gravity_shape onto the sequencer's gravity_body
BODY_FILES = {"itokawa_gaskell_q64_24578v_49152f_km_clean.obj": "itokawa",
              "itokawa_geodesynets_8112v_16220f_km.obj": "itokawa_16220",
              "itokawa_geodesynets_813v_1622f_km.obj": "itokawa_1622",
              "bennu_osirisrex_geodesynets_7374v_14744f_km.obj": "bennu",
              "bennu_osirisrex_geodesynets_739v_1474f_km.obj": "bennu_1474",
              "eros_856v_1708f_km_basilisk.txt": "eros",
              "eros_basilisk_3897v_7790f_km_0based.tab": "eros_7790"}
REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))


def resolve(path, scenario_path):
    """A scenario's relative path as scenario.c resolves it: the scenario's dir, then the repository root."""
    if os.path.isabs(path):
        return path
    for base in (os.path.dirname(os.path.abspath(scenario_path)), REPO):
        p = os.path.join(base, path)
        if os.path.exists(p):
            return p
    fail("params.gains_file %s not found (next to the scenario or in the repository)" % path)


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
    ap.add_argument("--gravity-from-scenario", action="store_true",
                    help="sequencers plan on the scenario's gravity_shape (bodies.h mesh) instead of the body's")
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
    # the sequencer's gravity model. The batch runner flies and plans on body.gravity_shape; the graph's
    # dynamics node flies the bodies.h mesh of `body` (gravity and contact), and the executive's map must
    # be the field it flies in: planning on itokawa_16220 while the dynamics flew the 49152-face mesh
    # missed the hover point by 5 m and under-braked (the net braking deceleration 8 % below the plan's).
    # --gravity-from-scenario maps gravity_shape onto a bodies.h name (BODY_FILES) for a dynamics node that
    # flies it too (not yet: the dynamics node has no such parameter).
    gravity_body = body
    if a.gravity_from_scenario and not a.body and isinstance(sc.get("body"), dict) and sc["body"].get("gravity_shape"):
        gravity_body = BODY_FILES.get(os.path.basename(str(sc["body"]["gravity_shape"])), body)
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

    if not isinstance(params, dict):
        fail("%s: params must be a mapping" % a.scenario)
    nav = params.get("navigation", "truth")
    if nav != "truth":
        fail("%s: params.navigation %s: the ROS graph flies navigation truth only (the batch runner: ./amigo sim)"
             % (a.scenario, nav))
    act = {k: float(params[k]) for k in ACTUATOR_KEYS if k in params}
    hx = {}
    for k in HOPEXEC_KEYS:
        if k in params:
            hx[k] = int(params[k]) if k in HOPEXEC_INT_KEYS else float(params[k])
    if "dt_s" in params:
        dt = float(params["dt_s"])
        act["valve_period_s"] = dt
        act["watchdog_timeout_s"] = max(2.0, 2.0 * dt)
    gains = {}
    if params.get("gains_file"):
        try:
            with open(resolve(str(params["gains_file"]), a.scenario)) as f:
                gains = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError) as e:
            fail("params.gains_file: %s" % e)
        if not isinstance(gains, dict):
            fail("params.gains_file: not a mapping")
        gains = {k: v for k, v in gains.items() if k != "dt_s"}
    if "dt_s" in params:
        gains["dt_s"] = float(params["dt_s"])
    seq_over = {}
    dwell = float(a.dwell_s) if a.dwell_s != "" else params.get("dwell_s")
    if dwell is not None:
        seq_over["science_dwell_s"] = float(dwell)
    if "upright_tilt_rad" in params:
        seq_over["tilt_max_rad"] = float(params["upright_tilt_rad"])
    # up-righting done below params.upright_ok_rad (the batch runner's default 0.35 rad, scenario.c)
    seq_over["tilt_ok_rad"] = float(params.get("upright_ok_rad", 0.35))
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
        if seq_over:
            seq["sequencer"] = dict(seq_over)
        if hx:
            seq["hopexec"] = dict(hx)
        over = {"sequencer": seq, "hop_planner": {"planner": {"cone_half_angle_rad": cone}},
                "attitude_controller": dict(gains)}
        if act:
            seq["actuators"] = dict(act)
            over["actuator_bridge"] = dict(act)
            over["attitude_controller"]["actuators"] = dict(act)
            over["hop_planner"]["actuators"] = {k: v for k, v in act.items() if k in ACTUATOR_KEYS}
        with open("%s-%s.yaml" % (base, ns), "w") as f:
            yaml.safe_dump(over, f, default_flow_style=None)
    with open(base + "-initial.yaml", "w") as f:
        yaml.safe_dump({"initial": initial}, f, default_flow_style=None)
    world = {}
    contact = {k: float(params[k]) for k in CONTACT_KEYS if k in params}
    if contact:
        world["contact"] = contact
    if act:
        world["actuators"] = {k: v for k, v in act.items() if k in ("thrust_n", "isp_s")}
    # a scenario is flown in lockstep (the dynamics node waits for every robot's command of each control
    # instant, as the batch runner applies it): reproducible, independent of machine load
    world["lockstep"] = bool(getattr(a, "lockstep", True))
    with open(base + "-world.yaml", "w") as f:
        yaml.safe_dump(world, f, default_flow_style=None)

    q = quoteattr
    lines = ['<?xml version="1.0"?>',
             "<!-- generated by launch/scenario_launch.py from %s: do not edit -->" % os.path.abspath(a.scenario).replace("--", "- -"),
             "<launch>",
             '  <param name="/amigo/scenario" value=%s/>' % q(str(sc.get("scenario", os.path.basename(a.scenario)))),
             '  <param name="/amigo/t_max_s" value="%g"/>' % float(params.get("t_max_s", 43200.0)),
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
                  '    <arg name="gravity_body" value=%s/>' % q(gravity_body),
                  '    <arg name="overrides" value=%s/>' % q("%s-%s.yaml" % (base, ns)),
                  "  </include>"]
    lines.append("</launch>")
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    sys.stdout.write(a.out)


if __name__ == "__main__":
    main()
