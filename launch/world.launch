<?xml version="1.0"?>
<!-- The simulated world: the dynamics node (one for all robots) publishing /clock, odom and TF.
     Every node of the graph runs on its sim time (/use_sim_time). -->
<launch>
  <arg name="n_robots" default="1" doc="robots amigo_1 .. amigo_N (initial states in config/initial_states.yaml)"/>
  <arg name="body" default="itokawa"/>
  <arg name="real_time_factor" default="20.0" doc="sim seconds per wall second"/>
  <arg name="initial_states" default="$(find amigo)/config/initial_states.yaml"/>
  <arg name="extra_params" default="" doc="optional YAML loaded last into the dynamics node (tests: dt_s, ...)"/>
  <param name="/use_sim_time" value="true"/>
  <node name="dynamics" pkg="amigo_dynamics" type="dynamics_node" required="true" output="screen">
    <rosparam file="$(find amigo)/config/dynamics.yaml" command="load"/>
    <rosparam file="$(find amigo)/config/actuators.yaml" command="load" ns="actuators"/>
    <rosparam file="$(find amigo)/config/contact.yaml" command="load" ns="contact"/>
    <rosparam file="$(arg initial_states)" command="load"/>
    <param name="n_robots" value="$(arg n_robots)"/>
    <param name="body" value="$(arg body)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <rosparam file="$(arg extra_params)" command="load" if="$(eval arg('extra_params') != '')"/>
  </node>
</launch>
