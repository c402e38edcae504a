<?xml version="1.0"?>
<package format="2">
  <name>amigo_msgs</name>
  <version>0.1.0</version>
  <description>AMIGO messages and services for what has no standard ROS form: nozzle and wheel
    states, hop plans, tracking estimates, robot status. Every field carries its unit and frame.</description>
  <maintainer email="amigo-gnc@example.com">AMIGO GNC developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
</package>
