<?xml version="1.0"?>
<!-- One robot's node set, in the namespace <robot>/ with TF prefix <robot>/ (the URDF is generated with
     prefixed link names: urdf/gen_urdf.py - -prefix, since Debian's robot_state_publisher 1.15 has no
     frame_prefix). The world (dynamics node) is launch/world.launch. Topics: docs/ros_api.md. -->
<launch>
  <arg name="robot" default="amigo_1"/>
  <arg name="body" default="itokawa"/>
  <arg name="gravity_body" default="$(arg body)" doc="bodies.h mesh of the sequencer's gravity model (the batch runner's gravity_shape)"/>
  <arg name="overrides" default="" doc="optional YAML loaded last into the robot's namespace: keys per node
       (actuator_bridge, attitude_controller, hop_planner, sequencer: route/sites_m, sequencer/*, ...)"/>
  <group ns="$(arg robot)">
    <param name="robot_description" command="python3 $(find amigo)/urdf/gen_urdf.py --prefix $(arg robot)/"/>
    <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>
    <node name="actuator_bridge" pkg="amigo_gnc" type="actuator_bridge_node" required="true" output="screen">
      <rosparam file="$(find amigo)/config/actuators.yaml" command="load"/>
    </node>
    <node name="attitude_controller" pkg="amigo_gnc" type="attitude_controller_node" required="true" output="screen">
      <rosparam file="$(find amigo)/config/asmc.yaml" command="load"/>
      <rosparam file="$(find amigo)/config/actuators.yaml" command="load" ns="actuators"/>
      <rosparam file="$(find amigo)/config/attitude_controller.yaml" command="load"/>
    </node>
    <node name="hop_planner" pkg="amigo_gnc" type="hop_planner_node" output="screen">
      <param name="body" value="$(arg body)"/>
      <param name="path_samples_per_leg" value="50"/>
      <rosparam file="$(find amigo)/config/actuators.yaml" command="load" ns="actuators"/>
      <rosparam file="$(find amigo)/config/planner.yaml" command="load" ns="planner"/>
    </node>
    <!-- hop sequencer (the on-board hop executive, hopexec.h): without ~route/sites_m (overrides) it only
         reports IDLE on robot_status and loads neither the world nor the URDF -->
    <node name="sequencer" pkg="amigo_gnc" type="sequencer_node" required="true" output="screen">
      <param name="body" value="$(arg body)"/>
      <param name="gravity_body" value="$(arg gravity_body)"/>
      <rosparam file="$(find amigo)/config/sequencer.yaml" command="load"/>
      <rosparam file="$(find amigo)/config/actuators.yaml" command="load" ns="actuators"/>
    </node>
    <rosparam file="$(arg overrides)" command="load" if="$(eval arg('overrides') != '')"/>
  </group>
</launch>
