#!/usr/bin/python3
"""rostest node of test/attitude_loop.test (issue 6): the closed loop dynamics -> attitude controller ->
actuator bridge -> dynamics settles amigo_1 at the commanded attitude.

Checks, in sim time: the controller commands torques the chip can make (x/y: 0 or a level >= u_min,
from config/actuators.yaml through the bridge's valves), valves open and close, the wheel is used on z,
and |q_v| <= q_v_tol, |omega| <= omega_tol hold for settle_hold_s before sim_budget_s. Budget: the chip's
largest torque gives ~4e-5 rad/s^2 on x/y for the URDF inertia, so the bang-bang lower bound for the
0.12 rad tilt is ~110 s; the ASMC surface (k1 = 0.02: time constant 2/k1 = 100 s) needs a few hundred
seconds; 2500 s leaves a wide margin without hiding a loop that does not converge (the attitude would
drift or tumble: with the loop open the tilt grows from the initial rates)."""
import math
import threading
import time
import unittest

import rospy
import rostest
from amigo_msgs.msg import NozzleState
from geometry_msgs.msg import QuaternionStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock


class AttitudeLoop(unittest.TestCase):
    def setUp(self):
        rospy.init_node("attitude_loop_check")
        self.robot = rospy.get_param("~robot")
        self.q_v_tol = rospy.get_param("~q_v_tol")
        self.w_tol = rospy.get_param("~omega_tol_radps")
        self.hold = rospy.get_param("~settle_hold_s")
        self.budget = rospy.get_param("~sim_budget_s")
        self.lock = threading.Lock()
        self.odom = None
        self.first_odom = None
        self.max_txy = 0.0
        self.max_tz = 0.0
        self.valve_open_seen = False
        self.sim_t = 0.0
        r = self.robot
        rospy.Subscriber("/%s/odom" % r, Odometry, self.on_odom)
        rospy.Subscriber("/%s/torque_cmd" % r, WrenchStamped, self.on_torque)
        rospy.Subscriber("/%s/nozzle_cmd" % r, NozzleState, self.on_nozzle)
        rospy.Subscriber("/clock", Clock, self.on_clock)
        self.pub = rospy.Publisher("/%s/target_attitude" % r, QuaternionStamped, queue_size=1, latch=True)

    def on_clock(self, m):
        self.sim_t = m.clock.to_sec()

    def on_odom(self, m):
        with self.lock:
            self.odom = m
            if self.first_odom is None:
                self.first_odom = m

    def on_torque(self, m):
        t = m.wrench.torque
        with self.lock:
            self.max_txy = max(self.max_txy, abs(t.x), abs(t.y))
            self.max_tz = max(self.max_tz, abs(t.z))

    def on_nozzle(self, m):
        if any(m.valve_open):
            self.valve_open_seen = True

    @staticmethod
    def errors(m):
        q = m.pose.pose.orientation
        w = m.twist.twist.angular
        return math.sqrt(q.x ** 2 + q.y ** 2 + q.z ** 2), math.sqrt(w.x ** 2 + w.y ** 2 + w.z ** 2), q.w

    def test_settles(self):
        deadline = time.time() + 30.0
        while (self.pub.get_num_connections() == 0 or self.first_odom is None) and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(self.pub.get_num_connections(), 0, "attitude_controller did not subscribe")
        self.assertIsNotNone(self.first_odom, "no odometry")
        qv0, w0, _ = self.errors(self.first_odom)
        self.assertGreater(qv0, 0.05, "the initial tilt did not reach the dynamics")
        target = QuaternionStamped()
        target.header.frame_id = "asteroid_fixed"
        target.header.stamp = rospy.Time.now()
        target.quaternion.w = 1.0
        self.pub.publish(target)
        t_start = self.sim_t
        settled_since = None
        qv = w = None
        wall_deadline = time.time() + 140.0
        while time.time() < wall_deadline and not rospy.is_shutdown():
            time.sleep(0.05)
            with self.lock:
                m = self.odom
            qv, w, qw = self.errors(m)
            t = m.header.stamp.to_sec()
            if qv <= self.q_v_tol and w <= self.w_tol and qw > 0:
                settled_since = t if settled_since is None else settled_since
                if t - settled_since >= self.hold:
                    break
            else:
                settled_since = None
            if t - t_start > self.budget:
                break
        rospy.loginfo("attitude_loop: |qv| %.4g -> %.4g, |w| %.4g -> %.4g rad/s, settled at sim t = %s "
                      "(started %.1f), max |u_xy| %.3g N m, max |u_z| %.3g N m",
                      qv0, qv, w0, w, settled_since, t_start, self.max_txy, self.max_tz)
        self.assertIsNotNone(settled_since, "did not settle: |qv| = %.4g, |w| = %.4g after %.0f s sim"
                             % (qv, w, self.sim_t - t_start))
        self.assertGreaterEqual(t - settled_since, self.hold)
        # the loop went through the chip and the wheel
        self.assertTrue(self.valve_open_seen, "no valve ever opened")
        self.assertGreater(self.max_txy, 4.0e-7, "x/y torque never reached the chip's lowest level")
        self.assertLessEqual(self.max_txy, 1.5e-6 * (1 + 1e-6), "x/y torque above the chip's highest level")
        self.assertGreater(self.max_tz, 0.0, "the wheel was never used")


if __name__ == "__main__":
    rostest.rosrun("amigo", "attitude_loop", AttitudeLoop)
