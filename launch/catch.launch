<launch>
  <!-- The simulation plus the controller: catches throw after throw. Every sim.launch arg is accepted too. -->
  <arg name="gui" default="false" doc="Open PyBullet's GUI (needs a DISPLAY; headless otherwise)."/>
  <arg name="real_time" default="false" doc="Animate each move at its real duration in the GUI."/>
  <arg name="seed" default="-1" doc="Seed of the throws; the same seed gives the same throws. -1: random."/>
  <arg name="catch_pause" default="1.0" doc="Pause (s) after a catch before the next throw is drawn."/>
  <arg name="reveal_throw" default="false" doc="Publish the hidden throw on /debug/throw (teaching and tests only)."/>
  <arg name="strategy" default="greedy" doc="Catch strategy: greedy (the coursework's) or model."/>
  <arg name="throws" default="0" doc="Throws to catch before the controller prints its summary and exits; 0: forever."/>
  <arg name="max_moves" default="300" doc="Move budget per throw; when spent the throw is a miss and a new one is asked for."/>
  <arg name="home_selection" default="all" doc="greedy: all (try the four home waypoints) or fixed (home 3, facing +Y)."/>
  <arg name="motion" default="move_j" doc="Relative moves by move_j (move_j_pose, the report's choice) or move_l."/>
  <arg name="wait_timeout" default="30.0" doc="Seconds the controller waits for the simulation before giving up."/>
  <arg name="sim_ns" default="/throw_sim" doc="model: where the controller reads the simulation's throw ranges (its fit's bounds)."/>
  <arg name="required" default="true" doc="Shut the launch down when the controller exits (false for rostest)."/>

  <include file="$(find ur10_catch)/launch/sim.launch">
    <arg name="gui" value="$(arg gui)"/>
    <arg name="real_time" value="$(arg real_time)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="catch_pause" value="$(arg catch_pause)"/>
    <arg name="reveal_throw" value="$(arg reveal_throw)"/>
  </include>

  <node name="catch_controller" pkg="ur10_catch" type="catch_controller.py" output="screen"
        required="$(arg required)">
    <param name="strategy" value="$(arg strategy)"/>
    <param name="throws" value="$(arg throws)"/>
    <param name="max_moves" value="$(arg max_moves)"/>
    <param name="home_selection" value="$(arg home_selection)"/>
    <param name="motion" value="$(arg motion)"/>
    <param name="wait_timeout" value="$(arg wait_timeout)"/>
    <param name="sim_ns" value="$(arg sim_ns)"/>
  </node>
</launch>
