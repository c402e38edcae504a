<?xml version="1.0"?>
<!-- A swarm of n robots (amigo_1 .. amigo_n, n <= 8 with config/initial_states.yaml): the world plus one
     robot node set per robot (launch/robots.launch recurses over n). -->
<launch>
  <arg name="n" default="3"/>
  <arg name="body" default="itokawa"/>
  <arg name="real_time_factor" default="20.0"/>
  <include file="$(find amigo)/launch/world.launch">
    <arg name="n_robots" value="$(arg n)"/>
    <arg name="body" value="$(arg body)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>
  <include file="$(find amigo)/launch/robots.launch">
    <arg name="n" value="$(arg n)"/>
    <arg name="body" value="$(arg body)"/>
  </include>
</launch>
