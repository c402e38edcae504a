<?xml version="1.0"?>
<package format="2">
  <name>amigo_dynamics</name>
  <version>0.1.0</version>
  <description>AMIGO asteroid environment and robot dynamics: shape models, exact polyhedral gravity,
    disturbances, rigid body with reaction wheel, regolith contact, integrators (C11 core), and the
    dynamics (world simulator) node.</description>
  <maintainer email="amigo-gnc@example.com">AMIGO GNC developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>amigo_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2_ros</depend>
  <build_depend>liburdfdom-dev</build_depend>
  <test_depend>rosunit</test_depend>
</package>
