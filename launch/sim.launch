<?xml version="1.0"?>
<!-- One robot in the world (the single-robot demo): world.launch + robot.launch for amigo_1. -->
<launch>
  <arg name="body" default="itokawa"/>
  <arg name="real_time_factor" default="20.0"/>
  <arg name="initial_states" default="$(find amigo)/config/initial_states.yaml"/>
  <arg name="extra_params" default=""/>
  <include file="$(find amigo)/launch/world.launch">
    <arg name="n_robots" value="1"/>
    <arg name="body" value="$(arg body)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="initial_states" value="$(arg initial_states)"/>
    <arg name="extra_params" value="$(arg extra_params)"/>
  </include>
  <include file="$(find amigo)/launch/robot.launch">
    <arg name="robot" value="amigo_1"/>
    <arg name="body" value="$(arg body)"/>
  </include>
</launch>
