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
