<launch>
  <!-- The simulation plus the controller: catches throw after throw. The simulation's args are those of
       sim.launch (same names, same defaults), passed on with pass_all_args; the controller's follow. -->
  <arg name="profile" default="coursework" doc="Throw and error model, and motion rules: coursework (the course staff's ball_traj model, quirks included; URSim's motion: paths through the floor or the arm's own links and the elbow beyond +-pi executed, warned and counted) or exact (a launch box, the exact closest point, tool0 +z as the hand; such paths refused)."/>
  <arg name="robot" default="profile" doc="Motion rules: profile (the profile's: coursework URSim's, exact strict), ursim, strict, or real (a real UR10's: a protective stop before the first contact, every move refused until the dashboard's unlock_protective_stop; docs/driver.md)."/>
  <arg name="gui" default="false" doc="Open PyBullet's GUI (needs a DISPLAY; headless otherwise)."/>
  <arg name="real_time" default="false" doc="Play each move (and URScript sleeps) at wall speed, shown in the GUI if it is open."/>
  <arg name="seed" default="-1" doc="Seed of the throws; the same seed gives the same throws. -1: random."/>
  <arg name="publish_rate" default="10.0" doc="Rate (Hz) at which the latched state topics are republished."/>
  <arg name="joint_state_rate" default="125.0" doc="Rate (Hz) of /joint_states (and so of /tf): the UR driver's 125 Hz."/>
  <arg name="joint_order" default="urdf" doc="Order of /joint_states' names: urdf (base to wrist 3) or driver (the UR driver's: alphabetical, elbow_joint first)."/>
  <arg name="catch_pause" default="1.0" doc="Pause (s) after a catch before the next throw is drawn."/>
  <arg name="reveal_throw" default="false" doc="Publish the hidden throw on /debug/throw (teaching and tests only)."/>
  <arg name="distance_threshold" default="0.05" doc="Caught when the distance error (m) is below this ..."/>
  <arg name="angle_threshold" default="5.0" doc="... and the angular error (deg) is below this, at once."/>
  <arg name="distance_only" default="false" doc="The course's distance-only mode: caught on the distance alone (the angle is still reported)."/>
  <arg name="move_catches" default="true" doc="A move that ends caught counts the catch and the next throw follows after catch_pause; false: only /ball_traj catches (the staff node's rule)."/>
  <arg name="distance_noise" default="0.0" doc="Sensor noise: standard deviation (m) of the Gaussian added to every distance error published or returned; 0: exact. Caught is decided on the true errors."/>
  <arg name="angle_noise" default="0.0" doc="Sensor noise: standard deviation (deg) of the Gaussian added to every angular error; 0: exact."/>
  <arg name="throw_x_range" default="" doc="Launch point x range [low, high] (m, base); empty: the profile's."/>
  <arg name="throw_y_range" default="" doc="Launch point y range (m, forward); empty: the profile's."/>
  <arg name="throw_z_range" default="" doc="Launch point z range (m, up); empty: the profile's."/>
  <arg name="speed_range" default="" doc="Launch speed range (m/s); empty: the profile's (exact 0.1-1.5, coursework 0.5-1.5)."/>
  <arg name="down_angle_range" default="" doc="Launch angle below horizontal (deg); empty: the profile's (0-45)."/>
  <arg name="lateral_angle_range" default="" doc="Lateral heading angle (deg); empty: the profile's (-15 to 15)."/>
  <arg name="gravity" default="" doc="Gravity (m/s^2), no drag; empty: the profile's (9.81)."/>
  <arg name="rviz" default="false" doc="Open RViz with rviz/catch.rviz: the arm, /tf and /catch_markers (needs a DISPLAY)."/>

  <arg name="strategy" default="greedy" doc="Catch strategy: greedy (the coursework's), model, learned (the shipped policy, docs/learned.md), or an import path module:Class of your own (its folder on PYTHONPATH), e.g. my_search:RandomSearch."/>
  <arg name="strategy_options" default="" doc="The strategy's options as one YAML or JSON mapping, e.g. '{max_attempts: 8, fit: {loss: linear}}' (config fields of greedy, model and learned, constructor keywords of your own); empty: none."/>
  <arg name="throws" default="0" doc="Throws to catch before the controller prints its summary and exits; 0: forever."/>
  <arg name="max_moves" default="300" doc="Move budget per throw; when spent the throw is a miss and a new one is asked for."/>
  <arg name="home_selection" default="all" doc="greedy: all (try the four home waypoints) or fixed (home 3, facing +Y)."/>
  <arg name="motion" default="move_j" doc="Relative moves by move_j (move_j_pose, the report's choice) or move_l."/>
  <arg name="wait_timeout" default="30.0" doc="Seconds the controller waits for the simulation before giving up."/>
  <arg name="sim_ns" default="/throw_sim" doc="Where the controller reads the simulation's throw ranges, catch thresholds and catch pause."/>
  <arg name="required" default="true" doc="Shut the launch down when the controller exits (false for rostest)."/>

  <include file="$(find ur10_catch)/launch/sim.launch" pass_all_args="true"/>

  <node name="catch_controller" pkg="ur10_catch" type="catch_controller.py" output="screen"
        required="$(arg required)">
    <param name="strategy" value="$(arg strategy)"/>
    <param name="strategy_options" type="str" value="$(arg strategy_options)"/>
    <param name="throws" value="$(arg throws)"/>
    <param name="max_moves" value="$(arg max_moves)"/>
    <param name="home_selection" value="$(arg home_selection)"/>
    <param name="motion" value="$(arg motion)"/>
    <param name="wait_timeout" value="$(arg wait_timeout)"/>
    <param name="sim_ns" value="$(arg sim_ns)"/>
  </node>
</launch>
