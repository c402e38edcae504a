#!/usr/bin/python3
"""rostest node of test/node_params.test: each node is started in its own empty namespace (missing
parameters) or with one invalid value (the shim's own check, and a value only the core's
_params_validate refuses); it must exit with status 1 and advertise no topic in its namespace."""
import os
import subprocess
import unittest

import roslib.packages
import rospkg
import rospy
import rostest
import yaml

NODES = [("amigo_dynamics", "dynamics_node"), ("amigo_gnc", "actuator_bridge_node"),
         ("amigo_gnc", "attitude_controller_node"), ("amigo_gnc", "hop_planner_node"),
         ("amigo_gnc", "sequencer_node")]


def config(name):
    path = os.path.join(rospkg.RosPack().get_path("amigo"), "config", name)
    with open(path) as f:
        return yaml.safe_load(f)


class NodeParams(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("node_params_check")

    def run_node(self, pkg, exe, ns, name):
        paths = roslib.packages.find_node(pkg, exe)
        self.assertTrue(paths, "%s/%s not built" % (pkg, exe))
        env = dict(os.environ)
        p = subprocess.run([paths[0], "__ns:=" + ns, "__name:=" + name], env=env, capture_output=True, text=True,
                           timeout=60)
        topics = [t for t, _ in rospy.get_published_topics() if t.startswith(ns + "/")]
        return p.returncode, p.stdout + p.stderr, topics

    def check_fatal(self, pkg, exe, ns, name, expect_in_log):
        rc, log, topics = self.run_node(pkg, exe, ns, name)
        self.assertEqual(rc, 1, "%s: exit %d, log:\n%s" % (exe, rc, log))
        self.assertIn("FATAL", log, log)
        self.assertIn(expect_in_log, log, log)
        self.assertEqual(topics, [], "%s advertised %s before failing" % (exe, topics))

    def test_missing_parameters(self):
        for i, (pkg, exe) in enumerate(NODES):
            self.check_fatal(pkg, exe, "/missing_%d" % i, "node", "is missing")

    def test_invalid_value_shim_check(self):
        ns = "/invalid_thrust"
        a = config("actuators.yaml")
        a["thrust_n"] = -30e-6
        rospy.set_param(ns + "/bridge", a)
        self.check_fatal("amigo_gnc", "actuator_bridge_node", ns, "bridge", "thrust_n")

    def test_invalid_value_core_validate(self):
        # each value positive (passes the shim's reads) but r_outer < r_inner: only
        # amigo_actuators_params_validate refuses it
        ns = "/invalid_arms"
        a = config("actuators.yaml")
        a["r_inner_m"], a["r_outer_m"] = 0.035, 0.015
        rospy.set_param(ns + "/bridge", a)
        self.check_fatal("amigo_gnc", "actuator_bridge_node", ns, "bridge", "amigo_actuators_params_validate")

    def test_asmc_core_validate(self):
        ns = "/invalid_beta"
        g = config("asmc.yaml")
        g["beta"] = 0.5  # eqs 12, 14 need beta > 1: the core's validate refuses it
        g["actuators"] = config("actuators.yaml")
        g.update(config("attitude_controller.yaml"))
        rospy.set_param(ns + "/ctl", g)
        self.check_fatal("amigo_gnc", "attitude_controller_node", ns, "ctl", "amigo_asmc_params_validate")

    def sequencer_params(self):
        q = config("sequencer.yaml")
        q["actuators"] = config("actuators.yaml")
        q["body"] = "itokawa_1622"
        return q

    def test_sequencer_core_validate(self):
        # every value present and positive, but tilt_ok_rad > tilt_max_rad: only amigo_seq_params_validate
        # refuses it
        ns = "/invalid_tilt"
        q = self.sequencer_params()
        q["sequencer"]["tilt_ok_rad"] = 2.0 * q["sequencer"]["tilt_max_rad"]
        rospy.set_param(ns + "/seq", q)
        self.check_fatal("amigo_gnc", "sequencer_node", ns, "seq", "amigo_seq_params_validate")

    def test_hopexec_core_validate(self):
        # escape_fraction positive (passes the shim's read) but > 1: only amigo_hopexec_params_validate
        # refuses it (checked before the route, the world and the URDF are loaded)
        ns = "/invalid_escape"
        q = self.sequencer_params()
        q["hopexec"]["escape_fraction"] = 1.5
        rospy.set_param(ns + "/seq", q)
        self.check_fatal("amigo_gnc", "sequencer_node", ns, "seq", "amigo_hopexec_params_validate")

    def test_sequencer_route_needs_urdf(self):
        # a route makes the executive: without the robot's URDF (robot_description) the node refuses to start
        ns = "/no_urdf"
        q = self.sequencer_params()
        q["route"] = {"sites_m": [[54.35, 19.78, 113.51]]}
        rospy.set_param(ns + "/seq", q)
        self.check_fatal("amigo_gnc", "sequencer_node", ns, "seq", "robot_description")


if __name__ == "__main__":
    rostest.rosrun("amigo", "node_params", NodeParams)
