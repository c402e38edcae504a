<?xml version="1.0"?>
<package format="2">
  <name>amigo_gnc</name>
  <version>0.1.0</version>
  <description>AMIGO guidance and control: hop planner (shooting in polyhedral gravity), adaptive
    sliding-mode attitude control, up-righting, actuator allocation and the hop sequencer (C11 core),
    with the hop planner, attitude controller and actuator bridge nodes.</description>
  <maintainer email="amigo-gnc@example.com">AMIGO GNC developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>amigo_msgs</depend>
  <depend>amigo_dynamics</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <test_depend>rosunit</test_depend>
</package>
