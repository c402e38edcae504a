<?xml version="1.0"?>
<!-- robot.launch for amigo_1 .. amigo_<n>. roslaunch has no loops: this file includes robot.launch for
     amigo_<n> and then itself with n - 1 (the `if` stops the recursion at 1). -->
<launch>
  <arg name="n"/>
  <arg name="body" default="itokawa"/>
  <include file="$(find amigo)/launch/robot.launch">
    <arg name="robot" value="amigo_$(arg n)"/>
    <arg name="body" value="$(arg body)"/>
  </include>
  <include file="$(find amigo)/launch/robots.launch" if="$(eval arg('n') > 1)">
    <arg name="n" value="$(eval arg('n') - 1)"/>
    <arg name="body" value="$(arg body)"/>
  </include>
</launch>
