<?xml version="1.0"?>
<!-- A swarm on the asteroid. Two ways:
     - scenario:=FILE.yaml (what `./amigo run` uses): launch/scenario_launch.py turns the scenario
       (scenarios/*.yaml) into a launch file at parse time (robots amigo_1..N at their start sites,
       upright at rest; each robot's route in its sequencer; dwell, thrust, Isp, propellant, regolith from
       the scenario's params) and this file includes it. scenario_body:=NAME uses another bodies.h mesh
       (e.g. itokawa_1622, the coarse one); scenario_robots:=K only the first K robots; dwell_s:=S
       overrides params.dwell_s.
     - no scenario: n robots amigo_1 .. amigo_n (n <= 8 with config/initial_states.yaml), no routes (the
       sequencers report IDLE): the world plus one robot node set per robot (launch/robots.launch). -->
<launch>
  <arg name="scenario" default="" doc="scenario YAML (absolute path); empty: n robots without routes"/>
  <arg name="scenario_body" default="" doc="bodies.h name instead of the scenario's body.name"/>
  <arg name="scenario_robots" default="0" doc="only the first K robots of the scenario (0 = all)"/>
  <arg name="dwell_s" default="" doc="science dwell [s] instead of the scenario's params.dwell_s"/>
  <arg name="scenario_launch" default="/tmp/amigo_scenario_$(anon gen).launch" doc="generated launch file"/>
  <arg name="n" default="3"/>
  <arg name="body" default="itokawa"/>
  <arg name="real_time_factor" default="50.0"/>
  <group if="$(eval arg('scenario') != '')">
    <param name="/amigo/scenario_launch" command="python3 $(find amigo)/launch/scenario_launch.py $(arg scenario) $(arg scenario_launch) --real-time-factor $(arg real_time_factor) --max-robots $(arg scenario_robots) --body=$(arg scenario_body) --dwell-s=$(arg dwell_s)"/>
    <include file="$(arg scenario_launch)"/>
  </group>
  <group unless="$(eval arg('scenario') != '')">
    <include file="$(find amigo)/launch/world.launch">
      <arg name="n_robots" value="$(arg n)"/>
      <arg name="body" value="$(arg body)"/>
      <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    </include>
    <include file="$(find amigo)/launch/robots.launch">
      <arg name="n" value="$(arg n)"/>
      <arg name="body" value="$(arg body)"/>
    </include>
  </group>
</launch>
