<launch>
  <!-- What a controller written for the PDE-3433 course expects, in place of URSim + the UR ROS driver +
       the staff's ball_traj node: the simulation with the course's throw and error model (profile
       coursework), robot_description and /tf (base_link, base, ..., tool0) from robot_state_publisher,
       URScript on /ur_hardware_interface/script_command and the /ball_traj service
       (robot_control_simulation/ball_traj), and URSim's motion (docs/course.md, "URSim's motion"). Then:
       python3 my_course_controller.py -->
  <arg name="seed" default="-1" doc="Seed of the throws; the same seed gives the same throws. -1: random."/>
  <arg name="distance_only" default="false" doc="The staff node's distance-only mode: caught on the distance alone."/>
  <arg name="real_time" default="false" doc="Play each move (and URScript sleeps) at wall speed, shown in the GUI if it is open."/>
  <arg name="gui" default="false" doc="Open PyBullet's GUI (needs a DISPLAY; headless otherwise)."/>
  <arg name="reveal_throw" default="false" doc="Publish the hidden throw on /debug/throw (teaching and tests only)."/>
  <arg name="distance_noise" default="0.0" doc="Sensor noise: standard deviation (m) of the Gaussian on every distance error (ball_traj's too); 0: exact, as the staff node."/>
  <arg name="angle_noise" default="0.0" doc="Sensor noise: standard deviation (deg) of the Gaussian on every angular error; 0: exact."/>
  <arg name="robot" default="profile" doc="Motion rules: profile (the profile's: coursework URSim's, exact strict), ursim, strict, or real (a real UR10's: a protective stop before the first contact, every move refused until the dashboard's unlock_protective_stop; docs/driver.md)."/>
  <arg name="rviz" default="false" doc="Open RViz with rviz/catch.rviz: the arm, /tf and /catch_markers (needs a DISPLAY)."/>

  <include file="$(find ur10_catch)/launch/sim.launch">
    <arg name="profile" value="coursework"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="distance_only" value="$(arg distance_only)"/>
    <arg name="move_catches" value="false"/>   <!-- as with the staff node: a throw is caught through ball_traj -->
    <arg name="real_time" value="$(arg real_time)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="reveal_throw" value="$(arg reveal_throw)"/>
    <arg name="distance_noise" value="$(arg distance_noise)"/>
    <arg name="angle_noise" value="$(arg angle_noise)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="robot" value="$(arg robot)"/>
    <arg name="joint_order" value="driver"/>   <!-- /joint_states as the UR driver orders it -->
  </include>
</launch>
