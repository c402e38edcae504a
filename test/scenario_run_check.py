#!/usr/bin/python3
"""rostest node of test/scenario_run.test (issue 7: a short scenario end to end through the ROS graph):
launch/swarm.launch scenario:=... flies every robot through its route with the on-board hop executive
(amigo_gnc hopexec.h, the batch runner's) in each sequencer node, on the real graph (attitude controller,
actuator bridge, dynamics). Reference: the scenario's own success criterion, the batch runner's
(amigo_swarm mission.c): a site is reached when the robot comes to rest within params.site_tolerance_m of
it. Passes when, before ~sim_budget_s of sim time, every robot's robot_status reports
  - route_done with sites_reached == sites_planned == the scenario's number of sites,
  - the final landing error (rest point to the hop's aim point) <= site_tolerance_m (a landing outside it
    makes the executive fly a correction hop, as the batch runner: logged, not a failure),
  - never MODE_SAFE (the sequencer's FAULT),
and it went through ORIENT, BURN, COAST, TOUCHDOWN, SETTLE and SCIENCE in that order (the hop was flown
and settled through the graph, not skipped). The wall time is bounded by the rostest time-limit."""
import time
import unittest

import rospy
import rostest
import yaml
from amigo_msgs.msg import RobotStatus
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

NEEDED = ["MODE_ORIENT", "MODE_BURN", "MODE_COAST", "MODE_TOUCHDOWN", "MODE_SETTLE", "MODE_SCIENCE"]


class ScenarioRun(unittest.TestCase):
    def test_every_robot_reaches_its_sites(self):
        rospy.init_node("scenario_run_check")
        with open(rospy.get_param("~scenario")) as f:
            sc = yaml.safe_load(f)
        tol = float(sc["params"]["site_tolerance_m"])
        budget = float(rospy.get_param("~sim_budget_s"))
        robots = ["amigo_%d" % (i + 1) for i in range(len(sc["robots"]))]
        planned = {r: len(sc["robots"][i]["sites_m"]) for i, r in enumerate(robots)}
        seen, last, events = {r: [] for r in robots}, {}, []
        clock = [0.0]

        def on_status(r):
            def cb(m):
                if not seen[r] or seen[r][-1] != m.mode:
                    seen[r].append(m.mode)
                last[r] = m
            return cb
        subs = [rospy.Subscriber("/clock", Clock, lambda m: clock.__setitem__(0, m.clock.to_sec()))]
        for r in robots:
            subs.append(rospy.Subscriber("/%s/robot_status" % r, RobotStatus, on_status(r)))
            subs.append(rospy.Subscriber("/%s/events" % r, String, lambda m: events.append(m.data)))
        wall0 = time.time()

        def done(r):
            return r in last and (last[r].route_done or last[r].mode == RobotStatus.MODE_SAFE)
        while not rospy.is_shutdown() and clock[0] < budget and not all(done(r) for r in robots):
            time.sleep(0.2)
        for s_ in subs:
            s_.unregister()
        summary = {r: (last[r].sites_reached, last[r].sites_planned, last[r].hops, list(last[r].landing_errors_m),
                       last[r].bounces) if r in last else None for r in robots}
        rospy.loginfo("scenario_run: sim %.0f s in %.0f s wall; per robot (reached, planned, hops, landing errors, "
                      "bounces): %s; events:\n%s", clock[0], time.time() - wall0, summary, "\n".join(events))
        need = [getattr(RobotStatus, k) for k in NEEDED]
        for r in robots:
            self.assertIn(r, last, "%s: no robot_status" % r)
            s = last[r]
            modes = seen[r]
            self.assertNotIn(RobotStatus.MODE_SAFE, modes, "%s: sequencer fault, modes %s" % (r, modes))
            self.assertTrue(s.route_done, "%s: route not done by t=%.0f s (mode %s, modes %s)" % (r, clock[0], s.mode_name, modes))
            self.assertEqual(s.sites_planned, planned[r], r)
            self.assertEqual(s.sites_reached, planned[r], "%s: %d of %d sites reached" % (r, s.sites_reached, planned[r]))
            self.assertGreaterEqual(len(s.landing_errors_m), planned[r], r)
            # the landing that reached the (last) site is within the tolerance; earlier ones of a site may
            # exceed it (the executive then flies a correction hop, max_correction_hops, as the batch runner)
            self.assertLessEqual(s.landing_errors_m[-1], tol, "%s: final landing error %.2f m > %.1f m"
                                 % (r, s.landing_errors_m[-1], tol))
            self.assertTrue(all(k in modes for k in need), "%s: modes %s" % (r, modes))
            order = [modes.index(k) for k in need]
            self.assertEqual(order, sorted(order), "%s: modes out of order: %s" % (r, modes))


if __name__ == "__main__":
    rostest.rosrun("amigo", "scenario_run", ScenarioRun)
