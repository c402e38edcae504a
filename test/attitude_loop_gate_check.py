#!/usr/bin/python3
"""rostest node of test/attitude_loop_gate.test: the attitude controller under the sequencer's gate
(amigo_msgs/AttitudeGate; the hop executive's output, amigo_gnc hopexec.h). amigo_1 tumbles in free space
0.12 rad from the target, so the ungated ASMC would fire the chip on x/y (outside its dead band) and the
wheel on z. Phases, each held for phase_s of sim time after a settling margin of 2 control periods:
  1. gate inactive          -> every torque_cmd exactly zero (the ASMC is not stepped);
  2. active, xy_quiet       -> x/y exactly zero, z (wheel) non-zero;
  3. active                 -> x/y torque at a chip level (>= u_min 4.5e-7 N m, <= u_max 1.5e-6 N m);
  4. direct (eq 47 torque)  -> torque_cmd equals the gate's torque (to 1e-15 N m: a copy);
  5. a new reset_count      -> the controller's gate_resets counter (/diagnostics) increases;
  6. gate stale (not re-sent for > odom_timeout_s) -> zero torque again.
Exact zeros are the reference for phases 1, 2 and 6 (the shim writes 0.0); the level bounds of phase 3 come
from config/actuators.yaml (thrust 30 uN x arms 15 / 35 / 50 mm)."""
import threading
import time
import unittest

import rospy
import rostest
from amigo_msgs.msg import AttitudeGate
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import QuaternionStamped, WrenchStamped
from rosgraph_msgs.msg import Clock

PHASE_S = 6.0     # [s] sim time per phase
SETTLE_S = 1.5    # [s] sim time ignored after a gate change (controller period 0.5 s + delivery)


class AttitudeLoopGate(unittest.TestCase):
    def setUp(self):
        rospy.init_node("attitude_loop_gate_check")
        r = self.robot = rospy.get_param("~robot")
        self.lock = threading.Lock()
        self.sim_t = 0.0
        self.torques = []   # (sim t, x, y, z)
        self.resets = None
        rospy.Subscriber("/clock", Clock, self.on_clock)
        rospy.Subscriber("/%s/torque_cmd" % r, WrenchStamped, self.on_torque)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag)
        self.pub_t = rospy.Publisher("/%s/target_attitude" % r, QuaternionStamped, queue_size=1, latch=True)
        self.pub_g = rospy.Publisher("/%s/attitude_gate" % r, AttitudeGate, queue_size=10)
        self.gate = AttitudeGate()
        self.gate.header.frame_id = "%s/base_link" % r
        self.sending = True
        threading.Thread(target=self.send_loop, daemon=True).start()

    def on_clock(self, m):
        self.sim_t = m.clock.to_sec()

    def on_torque(self, m):
        t = m.wrench.torque
        with self.lock:
            self.torques.append((m.header.stamp.to_sec(), t.x, t.y, t.z))

    def on_diag(self, m):
        for s in m.status:
            if s.name.startswith("amigo_attitude_controller"):
                for kv in s.values:
                    if kv.key == "gate_resets":
                        self.resets = int(kv.value)

    def send_loop(self):  # the gate every 0.5 s of sim time, as the sequencer does
        last = -1.0
        while not rospy.is_shutdown():
            if self.sending and self.sim_t - last >= 0.5:
                last = self.sim_t
                with self.lock:
                    g = self.gate
                    g.header.stamp = rospy.Time.now()
                self.pub_g.publish(g)
            time.sleep(0.002)

    def phase(self, **kw):
        with self.lock:
            for k, v in kw.items():
                setattr(self.gate, k, v)
        t0 = self.sim_t
        wall = time.time() + 40.0
        while self.sim_t < t0 + SETTLE_S + PHASE_S and time.time() < wall:
            time.sleep(0.02)
        with self.lock:
            return [x for x in self.torques if t0 + SETTLE_S <= x[0] <= t0 + SETTLE_S + PHASE_S]

    def test_gate(self):
        deadline = time.time() + 30.0
        while (self.pub_g.get_num_connections() == 0 or self.pub_t.get_num_connections() == 0) and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(self.pub_g.get_num_connections(), 0, "attitude_controller did not subscribe attitude_gate")
        target = QuaternionStamped()
        target.header.frame_id = "asteroid_fixed"
        target.quaternion.w = 1.0
        self.pub_t.publish(target)

        off = self.phase(active=False, xy_quiet=False, direct=False, reset_count=0)
        self.assertGreater(len(off), 5, "too few torque commands while inactive")
        self.assertTrue(all(x[1] == 0.0 and x[2] == 0.0 and x[3] == 0.0 for x in off), "inactive gate: %s" % off[:5])

        quiet = self.phase(active=True, xy_quiet=True)
        self.assertGreater(len(quiet), 5)
        self.assertTrue(all(x[1] == 0.0 and x[2] == 0.0 for x in quiet), "xy_quiet: x/y not zero: %s" % quiet[:5])
        self.assertTrue(any(x[3] != 0.0 for x in quiet), "xy_quiet: the wheel (z) should still work")

        on = self.phase(active=True, xy_quiet=False)
        self.assertGreater(len(on), 5)
        big = max(max(abs(x[1]), abs(x[2])) for x in on)
        self.assertGreaterEqual(big, 4.5e-7 * (1 - 1e-9), "active: the ASMC never fired the chip (0.12 rad off)")
        self.assertLessEqual(big, 1.5e-6 * (1 + 1e-6), "active: x/y above the chip's largest level")

        r0 = self.resets
        u = (1.05e-6, -4.5e-7, 2.0e-5)
        with self.lock:
            self.gate.torque_B_nm.x, self.gate.torque_B_nm.y, self.gate.torque_B_nm.z = u
        direct = self.phase(direct=True, reset_count=1)
        self.assertGreater(len(direct), 5)
        for x in direct:
            for k in range(3):
                self.assertLessEqual(abs(x[k + 1] - u[k]), 1e-15, "direct torque not forwarded: %s" % (x,))
        wall = time.time() + 20.0
        while (self.resets is None or r0 is None or self.resets <= r0) and time.time() < wall:
            time.sleep(0.1)
        self.assertIsNotNone(self.resets, "no gate_resets in /diagnostics")
        self.assertGreater(self.resets, r0 if r0 is not None else 0, "a new reset_count did not reset the ASMC")

        self.sending = False  # stale gate: the controller falls back to zero torque, not to ungated control
        with self.lock:
            self.gate.direct = False
        stale = self.phase()
        stale = [x for x in stale if x[0] >= stale[0][0] + 2.5] if stale else stale  # > odom_timeout_s 2 s
        self.assertGreater(len(stale), 3)
        self.assertTrue(all(x[1] == 0.0 and x[2] == 0.0 and x[3] == 0.0 for x in stale), "stale gate: %s" % stale[:5])


if __name__ == "__main__":
    rostest.rosrun("amigo", "attitude_loop_gate", AttitudeLoopGate)
