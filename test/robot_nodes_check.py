#!/usr/bin/python3
"""rostest node of test/robot_nodes.test: the documented topics, their types and frames, the plan_hop
service and the TF tree of one robot appear (docs/ros_api.md). Timeouts are wall-clock (the graph runs
on sim time from the dynamics node's /clock)."""
import time
import unittest

import rospy
import rostest
import tf2_ros

WALL_TIMEOUT_S = 30.0


class RobotNodes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("robot_nodes_check")
        cls.robot = rospy.get_param("~robot")
        cls.buf = tf2_ros.Buffer(cache_time=rospy.Duration(600.0))
        cls.listener = tf2_ros.TransformListener(cls.buf)

    def topic_types(self):
        return dict(rospy.get_published_topics())

    def wait_for(self, topic, msg_type):
        import roslib.message
        cls = roslib.message.get_message_class(msg_type)
        self.assertIsNotNone(cls, msg_type)
        return rospy.wait_for_message(topic, cls, timeout=WALL_TIMEOUT_S)

    def test_topics_flow(self):
        r = self.robot
        # topics that must carry messages (publisher -> what it publishes)
        flowing = {
            "/clock": "rosgraph_msgs/Clock",
            "/diagnostics": "diagnostic_msgs/DiagnosticArray",
            "/%s/odom" % r: "nav_msgs/Odometry",
            "/%s/wheel_state" % r: "amigo_msgs/WheelState",
            "/%s/nozzle_state" % r: "amigo_msgs/NozzleState",
            "/%s/contact" % r: "amigo_msgs/ContactState",
            "/%s/joint_states" % r: "sensor_msgs/JointState",
            "/%s/torque_cmd" % r: "geometry_msgs/WrenchStamped",
            "/%s/wrench_cmd" % r: "geometry_msgs/WrenchStamped",
            "/%s/nozzle_cmd" % r: "amigo_msgs/NozzleState",
            "/%s/wheel_cmd" % r: "amigo_msgs/WheelState",
            "/%s/robot_status" % r: "amigo_msgs/RobotStatus",
        }
        msgs = {}
        for topic, typ in flowing.items():
            msgs[topic] = self.wait_for(topic, typ)
        odom = msgs["/%s/odom" % r]
        self.assertEqual(odom.header.frame_id, "asteroid_fixed")
        self.assertEqual(odom.child_frame_id, "%s/base_link" % r)
        for t in ("wheel_state", "nozzle_state", "torque_cmd", "wrench_cmd", "nozzle_cmd", "wheel_cmd"):
            self.assertEqual(msgs["/%s/%s" % (r, t)].header.frame_id, "%s/base_link" % r, t)
        self.assertEqual(msgs["/%s/contact" % r].header.frame_id, "asteroid_fixed")
        self.assertEqual(msgs["/%s/robot_status" % r].robot, r)
        # the sim clock runs
        c0 = msgs["/clock"].clock.to_sec()
        time.sleep(0.5)
        c1 = self.wait_for("/clock", "rosgraph_msgs/Clock").clock.to_sec()
        self.assertGreater(c1, c0)
        # advertised (latched plan topics: nothing is published until a plan exists)
        types = self.topic_types()
        for topic, typ in (("/%s/hop_plan" % r, "amigo_msgs/HopPlan"), ("/%s/planned_path" % r, "nav_msgs/Path")):
            self.assertEqual(types.get(topic), typ, topic)
        rospy.wait_for_service("/%s/plan_hop" % r, timeout=WALL_TIMEOUT_S)

    def test_plan_hop(self):
        """plan_hop plans a ~10 m hop on Itokawa (the planner core through the node) and publishes the
        plan and its path (latched); a degenerate request (start = goal) is refused with a reason."""
        from amigo_msgs.msg import HopPlan
        from amigo_msgs.srv import PlanHop, PlanHopRequest
        from geometry_msgs.msg import Point
        from nav_msgs.msg import Path
        r = self.robot
        rospy.wait_for_service("/%s/plan_hop" % r, timeout=WALL_TIMEOUT_S)
        call = rospy.ServiceProxy("/%s/plan_hop" % r, PlanHop)
        req = PlanHopRequest(robot=r, from_m=Point(20.0, 0.0, 200.0), via_m=[], to_m=Point(10.0, 0.0, 200.0), tof_s=0.0)
        res = call(req)
        self.assertTrue(res.ok, res.error)
        self.assertGreaterEqual(len(res.plan.legs), 1)
        leg = res.plan.legs[-1]
        self.assertLessEqual(leg.landing_error_m, 0.25)   # issue 5: within 0.25 m of the target
        self.assertGreater(leg.burn_s, 0.0)
        self.assertGreater(leg.propellant_kg, 0.0)
        self.assertEqual(res.plan.header.frame_id, "asteroid_fixed")
        path = rospy.wait_for_message("/%s/planned_path" % r, Path, timeout=WALL_TIMEOUT_S)
        self.assertEqual(path.header.frame_id, "asteroid_fixed")
        self.assertGreater(len(path.poses), 2)
        end = path.poses[-1].pose.position
        d = ((end.x - leg.landing_m.x) ** 2 + (end.y - leg.landing_m.y) ** 2 + (end.z - leg.landing_m.z) ** 2) ** 0.5
        self.assertLessEqual(d, 0.25, "the path does not end at the landing")
        plan = rospy.wait_for_message("/%s/hop_plan" % r, HopPlan, timeout=WALL_TIMEOUT_S)
        self.assertEqual(plan.robot, r)
        bad = call(PlanHopRequest(robot=r, from_m=Point(20.0, 0.0, 200.0), via_m=[], to_m=Point(20.0, 0.0, 200.0), tof_s=0.0))
        self.assertFalse(bad.ok)
        self.assertNotEqual(bad.error, "")

    def diag_value(self, name, key):
        from diagnostic_msgs.msg import DiagnosticArray
        deadline = time.time() + WALL_TIMEOUT_S
        while time.time() < deadline:
            m = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=WALL_TIMEOUT_S)
            for st in m.status:
                if st.name == name:
                    for kv in st.values:
                        if kv.key == key:
                            return int(kv.value)
                    return 0
        self.fail("no diagnostics from %s" % name)

    def test_dynamics_rejects_bad_inputs(self):
        """NaN and beyond-limit commands are rejected, counted in /diagnostics and never integrated."""
        from amigo_msgs.msg import NozzleState, WheelState
        from nav_msgs.msg import Odometry
        r = self.robot
        pub_n = rospy.Publisher("/%s/nozzle_cmd" % r, NozzleState, queue_size=10)
        pub_w = rospy.Publisher("/%s/wheel_cmd" % r, WheelState, queue_size=10)
        deadline = time.time() + WALL_TIMEOUT_S
        while (pub_n.get_num_connections() == 0 or pub_w.get_num_connections() == 0) and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(pub_n.get_num_connections(), 0)
        # let the robot settle after its start 2 mm above the surface (fall ~6 s, bounces): sim t > 60 s
        from rosgraph_msgs.msg import Clock
        while rospy.wait_for_message("/clock", Clock, timeout=WALL_TIMEOUT_S).clock.to_sec() < 60.0:
            time.sleep(0.1)
        o0 = rospy.wait_for_message("/%s/odom" % r, Odometry, timeout=WALL_TIMEOUT_S)
        n_nan = NozzleState()
        n_nan.header.frame_id = "%s/base_link" % r
        n_nan.valve_period_s = 0.5
        n_nan.thrust_n = [float("nan")] + [0.0] * 7
        n_big = NozzleState()
        n_big.header.frame_id = "%s/base_link" % r
        n_big.valve_period_s = 0.5
        n_big.on_time_s = [0.5] * 8
        n_big.thrust_n = [1.0] * 8        # 1 N per nozzle: 33000 x the chip's 30 uN
        w_big = WheelState()
        w_big.header.frame_id = "%s/base_link" % r
        w_big.torque_nm = 1.0              # 10000 x the wheel motor's limit
        key_nan = "rejected_%s_nozzle_cmd_nonfinite" % r
        key_big = "rejected_%s_nozzle_cmd_thrust_range" % r
        key_w = "rejected_%s_wheel_cmd_torque_range" % r
        for _ in range(5):
            pub_n.publish(n_nan)
            pub_n.publish(n_big)
            pub_w.publish(w_big)
            time.sleep(0.1)
        deadline = time.time() + WALL_TIMEOUT_S
        counts = (0, 0, 0)
        while time.time() < deadline and min(counts) < 5:
            counts = tuple(self.diag_value("amigo_dynamics", k) for k in (key_nan, key_big, key_w))
        self.assertGreaterEqual(counts[0], 5, key_nan)
        self.assertGreaterEqual(counts[1], 5, key_big)
        self.assertGreaterEqual(counts[2], 5, key_w)
        # never integrated: 8 N on ~1.07 kg for even one 0.05 s step gives ~0.4 m/s (metres within the
        # second); the robot settling on its facets after the start moves ~1e-4 m/s at most: 1 cm, 1 cm/s
        time.sleep(1.0)
        o1 = rospy.wait_for_message("/%s/odom" % r, Odometry, timeout=WALL_TIMEOUT_S)
        a, b = o0.pose.pose.position, o1.pose.pose.position
        moved = ((a.x - b.x) ** 2 + (a.y - b.y) ** 2 + (a.z - b.z) ** 2) ** 0.5
        self.assertLess(moved, 1e-2, "moved %.4g m from t=%.1f to t=%.1f s" % (moved, o0.header.stamp.to_sec(), o1.header.stamp.to_sec()))
        v = o1.twist.twist.linear
        self.assertLess((v.x ** 2 + v.y ** 2 + v.z ** 2) ** 0.5, 1e-2)
        w = o1.twist.twist.angular
        self.assertLess((w.x ** 2 + w.y ** 2 + w.z ** 2) ** 0.5, 1e-2)

    def test_hop_burn(self):
        """hop_burn_cmd -> the bridge opens all 8 valves -> the dynamics applies 8 x 30 uN along body +z:
        the robot (upright on Itokawa, weight ~1e-4 N) leaves the ground and climbs. robot_status is the
        sequencer's (no route here: it stays IDLE and commands nothing)."""
        from amigo_msgs.msg import NozzleState, RobotStatus
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from std_msgs.msg import Bool
        r = self.robot
        pub = rospy.Publisher("/%s/hop_burn_cmd" % r, Bool, queue_size=1)
        deadline = time.time() + WALL_TIMEOUT_S
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(pub.get_num_connections(), 0)
        while rospy.wait_for_message("/clock", Clock, timeout=WALL_TIMEOUT_S).clock.to_sec() < 60.0:
            time.sleep(0.1)  # settled after the start (see test_dynamics_rejects_bad_inputs)
        seen = {"all_open": False, "status_idle": False}

        def on_nozzle(m):
            if all(m.valve_open) and all(abs(t - 30e-6) < 1e-9 for t in m.thrust_n):
                seen["all_open"] = True

        def on_status(m):
            if m.mode == RobotStatus.MODE_IDLE and m.mode_name == "idle":
                seen["status_idle"] = True
        subs = [rospy.Subscriber("/%s/nozzle_state" % r, NozzleState, on_nozzle),
                rospy.Subscriber("/%s/robot_status" % r, RobotStatus, on_status)]
        o0 = rospy.wait_for_message("/%s/odom" % r, Odometry, timeout=WALL_TIMEOUT_S)
        t0 = o0.header.stamp.to_sec()
        while not rospy.is_shutdown():
            pub.publish(Bool(data=True))
            time.sleep(0.1)
            o1 = rospy.wait_for_message("/%s/odom" % r, Odometry, timeout=WALL_TIMEOUT_S)
            if o1.header.stamp.to_sec() - t0 > 60.0:
                break
        pub.publish(Bool(data=False))
        for s_ in subs:
            s_.unregister()
        self.assertTrue(seen["all_open"], "nozzle_state never showed all 8 valves at 30 uN")
        self.assertTrue(seen["status_idle"], "the route-less sequencer's robot_status never reported IDLE")
        # climbed along its body z (= the outward normal: it started upright): net ~1.3e-4 m/s^2 for
        # ~60 s gives ~8 mm/s and ~0.2 m; require clearly more than any settling motion (1 cm/s, 1 cm)
        v = o1.twist.twist.linear  # body axes
        a, b = o0.pose.pose.position, o1.pose.pose.position
        rospy.loginfo("hop_burn: %.1f s of burn: body-z velocity %.4g m/s, moved %.4g m", o1.header.stamp.to_sec() - t0,
                      v.z, ((a.x - b.x) ** 2 + (a.y - b.y) ** 2 + (a.z - b.z) ** 2) ** 0.5)
        self.assertGreater(v.z, 2e-3, "body-z velocity after the burn: %.3g m/s" % v.z)
        self.assertGreater(((a.x - b.x) ** 2 + (a.y - b.y) ** 2 + (a.z - b.z) ** 2) ** 0.5, 0.03)

    def test_tf_frames(self):
        r = self.robot
        frames = ["asteroid_fixed", "%s/base_link" % r, "%s/cube_link" % r, "%s/sphere_link" % r,
                  "%s/chip_link" % r, "%s/wheel_link" % r,
                  "%s/camera_left_optical_frame" % r, "%s/camera_right_optical_frame" % r]
        frames += ["%s/nozzle_%d" % (r, i) for i in range(8)]
        deadline = time.time() + WALL_TIMEOUT_S
        missing = list(frames)
        while missing and time.time() < deadline and not rospy.is_shutdown():
            missing = [f for f in missing if not self.buf.can_transform("asteroid_inertial", f, rospy.Time(0))]
            time.sleep(0.1)
        self.assertEqual(missing, [], "frames not connected to asteroid_inertial: %s" % missing)
        # the nozzle frames sit where the URDF says: +x outer nozzle at y = +35 mm in base_link
        t = self.buf.lookup_transform("%s/base_link" % r, "%s/nozzle_1" % r, rospy.Time(0))
        self.assertAlmostEqual(t.transform.translation.y, 0.035, places=9)
        self.assertAlmostEqual(t.transform.translation.x, 0.0, places=9)


if __name__ == "__main__":
    rostest.rosrun("amigo", "robot_nodes", RobotNodes)
