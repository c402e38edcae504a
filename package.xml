<?xml version="1.0"?>
<package format="2">
  <name>amigo</name>
  <version>0.1.0</version>
  <description>AMIGO GNC bringup: launch files, robot model (URDF), scenarios, rviz configuration and
    the system-level tests of the AMIGO asteroid hopper swarm.</description>
  <maintainer email="amigo-gnc@example.com">AMIGO GNC developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>amigo_msgs</depend>
  <depend>amigo_dynamics</depend>
  <depend>amigo_gnc</depend>
  <depend>amigo_swarm</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <test_depend>rostest</test_depend>
</package>
