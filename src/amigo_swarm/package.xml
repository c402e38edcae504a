<?xml version="1.0"?>
<package format="2">
  <name>amigo_swarm</name>
  <version>0.1.0</version>
  <description>AMIGO swarm: mothership tracking (EKF), site assignment and coordination, the batch
    mission runner (C11 core), the Cyclone DDS link bridge and the mothership nodes.</description>
  <maintainer email="amigo-gnc@example.com">AMIGO GNC developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>amigo_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>amigo_dynamics</depend>
  <depend>amigo_gnc</depend>
</package>
