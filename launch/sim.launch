<launch>
  <!-- The simulation alone: a PyBullet UR10 with a hidden throw, driven through services, URScript
       (/ur_hardware_interface/script_command) or the course's /ball_traj; robot_state_publisher makes /tf
       (base_link, base, ..., tool0) from the simulation's /joint_states. Poses are in base. -->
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

  <param name="robot_description" textfile="$(find ur10_catch)/urdf/ur10.urdf"/>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
    <!-- On loopback (make demo, the tests), a shim keeps this roscpp node's XML-RPC server off other
         interfaces: docs/network.md, "Loopback by default". Empty otherwise. -->
    <env name="LD_PRELOAD" value="$(optenv UR10_CATCH_LOOPBACK_PRELOAD)"/>
  </node>

  <node name="throw_sim" pkg="ur10_catch" type="throw_sim.py" output="screen" required="true">
    <param name="profile" value="$(arg profile)"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="real_time" value="$(arg real_time)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_rate" value="$(arg publish_rate)"/>
    <param name="joint_state_rate" value="$(arg joint_state_rate)"/>
    <param name="joint_order" value="$(arg joint_order)"/>
    <param name="catch_pause" value="$(arg catch_pause)"/>
    <param name="reveal_throw" value="$(arg reveal_throw)"/>
    <param name="distance_threshold" value="$(arg distance_threshold)"/>
    <param name="angle_threshold" value="$(arg angle_threshold)"/>
    <param name="distance_only" value="$(arg distance_only)"/>
    <param name="move_catches" value="$(arg move_catches)"/>
    <param name="distance_noise" value="$(arg distance_noise)"/>
    <param name="angle_noise" value="$(arg angle_noise)"/>
    <param if="$(eval gravity != '')" name="gravity" value="$(arg gravity)"/>
    <rosparam if="$(eval throw_x_range != '')" param="throw_x_range" subst_value="true">$(arg throw_x_range)</rosparam>
    <rosparam if="$(eval throw_y_range != '')" param="throw_y_range" subst_value="true">$(arg throw_y_range)</rosparam>
    <rosparam if="$(eval throw_z_range != '')" param="throw_z_range" subst_value="true">$(arg throw_z_range)</rosparam>
    <rosparam if="$(eval speed_range != '')" param="speed_range" subst_value="true">$(arg speed_range)</rosparam>
    <rosparam if="$(eval down_angle_range != '')" param="down_angle_range" subst_value="true">$(arg down_angle_range)</rosparam>
    <rosparam if="$(eval lateral_angle_range != '')" param="lateral_angle_range" subst_value="true">$(arg lateral_angle_range)</rosparam>
  </node>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(find ur10_catch)/rviz/catch.rviz">
    <env name="LD_PRELOAD" value="$(optenv UR10_CATCH_LOOPBACK_PRELOAD)"/>   <!-- roscpp: docs/network.md, "Loopback by default" -->
  </node>
</launch>
