#!/usr/bin/python3
"""rostest node of test/swarm.test: robots amigo_1..n each publish odometry with their own child frame,
have a complete prefixed TF tree, sit at distinct places, and run their own node set."""
import time
import unittest

import rosnode
import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry

WALL_TIMEOUT_S = 30.0


class Swarm(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("swarm_check")
        cls.n = rospy.get_param("~n")
        cls.buf = tf2_ros.Buffer(cache_time=rospy.Duration(600.0))
        cls.listener = tf2_ros.TransformListener(cls.buf)

    def test_robots(self):
        pos = []
        for i in range(1, self.n + 1):
            r = "amigo_%d" % i
            m = rospy.wait_for_message("/%s/odom" % r, Odometry, timeout=WALL_TIMEOUT_S)
            self.assertEqual(m.child_frame_id, "%s/base_link" % r)
            p = m.pose.pose.position
            pos.append((p.x, p.y, p.z))
            frames = ["%s/base_link" % r, "%s/nozzle_7" % r, "%s/sphere_link" % r, "%s/camera_right_optical_frame" % r]
            deadline = time.time() + WALL_TIMEOUT_S
            missing = frames
            while missing and time.time() < deadline:
                missing = [f for f in missing if not self.buf.can_transform("asteroid_inertial", f, rospy.Time(0))]
                time.sleep(0.1)
            self.assertEqual(missing, [], r)
        for i in range(len(pos)):
            for j in range(i + 1, len(pos)):
                d = sum((a - b) ** 2 for a, b in zip(pos[i], pos[j])) ** 0.5
                self.assertGreater(d, 1.0, "robots %d and %d overlap" % (i + 1, j + 1))
        nodes = set(rosnode.get_node_names())
        for i in range(1, self.n + 1):
            for nd in ("actuator_bridge", "attitude_controller", "hop_planner", "robot_state_publisher"):
                self.assertIn("/amigo_%d/%s" % (i, nd), nodes)


if __name__ == "__main__":
    rostest.rosrun("amigo", "swarm", Swarm)
