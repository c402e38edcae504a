#!/usr/bin/python3
"""rostest node of test/scenario_run.test (issue 7: a short scenario end to end through the ROS graph):
launch/swarm.launch scenario:=... drives every robot through its hop (sequencer -> plan_hop -> lift-off
and orient -> burn -> coast -> touchdown -> settle) on the real graph (attitude controller, actuator
bridge, dynamics). Passes when, for every robot, before ~sim_budget_s of sim time:
  - robot_status went through ORIENT, BURN, COAST and TOUCHDOWN in that order (the hop was flown; PLAN
    lasts ~1 s of sim time at the start and may precede the subscription), and never FAULT before it;
  - its first touchdown (the dynamics node's contact touchdowns counter moving after the burn) is within
    ~tolerance_m of its site (odom at that moment): the hop's accuracy through the graph.
Logged, not asserted (known gap, docs/ros_api.md): whether the robot then comes to rest (SETTLE) and
reaches SCIENCE: the graph lands at ~4 cm/s without the batch runner's braking stages, bounces for
1000-3000 s, usually comes to rest tipped, and up-righting by lift-off rarely succeeds."""
import math
import time
import unittest

import rospy
import rostest
import yaml
from amigo_msgs.msg import ContactState, RobotStatus
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

NEEDED = ["MODE_ORIENT", "MODE_BURN", "MODE_COAST", "MODE_TOUCHDOWN"]


class ScenarioRun(unittest.TestCase):
    def test_every_robot_flies_its_hop(self):
        rospy.init_node("scenario_run_check")
        with open(rospy.get_param("~scenario")) as f:
            sc = yaml.safe_load(f)
        tol = float(rospy.get_param("~tolerance_m"))
        budget = float(rospy.get_param("~sim_budget_s"))
        robots = ["amigo_%d" % (i + 1) for i in range(len(sc["robots"]))]
        site = {r: sc["robots"][i]["sites_m"][0] for i, r in enumerate(robots)}
        odom, seen, first_td, after_burn, td0, science = {}, {r: [] for r in robots}, {}, set(), {}, {}
        clock = [0.0]

        def dist(r, p):
            s = site[r]
            return math.sqrt((p.x - s[0]) ** 2 + (p.y - s[1]) ** 2 + (p.z - s[2]) ** 2)

        def on_odom(r):
            return lambda m: odom.__setitem__(r, m)

        def on_status(r):
            def cb(m):
                if not seen[r] or seen[r][-1] != m.mode:
                    seen[r].append(m.mode)
                if m.mode == RobotStatus.MODE_BURN:
                    after_burn.add(r)
                if m.mode == RobotStatus.MODE_SCIENCE and r in odom and r not in science:
                    science[r] = dist(r, odom[r].pose.pose.position)
            return cb

        def on_contact(r):
            def cb(m):
                if r not in after_burn:
                    td0[r] = m.touchdowns
                elif r not in first_td and m.touchdowns > td0.get(r, 0) and r in odom:
                    first_td[r] = (dist(r, odom[r].pose.pose.position), m.header.stamp.to_sec())
            return cb
        subs = [rospy.Subscriber("/clock", Clock, lambda m: clock.__setitem__(0, m.clock.to_sec()))]
        for r in robots:
            subs += [rospy.Subscriber("/%s/odom" % r, Odometry, on_odom(r)),
                     rospy.Subscriber("/%s/robot_status" % r, RobotStatus, on_status(r)),
                     rospy.Subscriber("/%s/contact" % r, ContactState, on_contact(r))]
        wall0 = time.time()
        need = [getattr(RobotStatus, k) for k in NEEDED]

        def done(r):
            return all(k in seen[r] for k in need) and r in first_td
        while not rospy.is_shutdown() and clock[0] < budget and not all(done(r) for r in robots):
            time.sleep(0.2)
        for s_ in subs:
            s_.unregister()
        rospy.loginfo("scenario_run: sim %.0f s in %.0f s wall; first touchdowns %s; settled %s; science %s", clock[0],
                      time.time() - wall0, first_td, [r for r in robots if RobotStatus.MODE_SETTLE in seen[r]], science)
        for r in robots:
            modes = seen[r]
            self.assertTrue(all(k in modes for k in need), "%s: modes %s by t=%.0f s" % (r, modes, clock[0]))
            self.assertNotIn(RobotStatus.MODE_SAFE, modes[:modes.index(RobotStatus.MODE_TOUCHDOWN)], r)
            order = [modes.index(k) for k in need]
            self.assertEqual(order, sorted(order), "%s: modes out of order: %s" % (r, modes))
            self.assertIn(r, first_td, "%s: no touchdown seen" % r)
            self.assertLessEqual(first_td[r][0], tol, "%s: first touchdown %.2f m from its site" % (r, first_td[r][0]))


if __name__ == "__main__":
    rostest.rosrun("amigo", "scenario_run", ScenarioRun)
