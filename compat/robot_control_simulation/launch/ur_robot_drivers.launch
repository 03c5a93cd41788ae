<launch>
  <!-- The course's first line, `roslaunch robot_control_simulation ur_robot_drivers.launch` (the staff's
       launch of URSim and the UR driver): here ur10_catch's coursework.launch, the simulated UR10 with the
       driver's topics, /tf and the /ball_traj service. The course's second line,
       `rosrun robot_control_simulation ball_traj`, then asks distance only or distance and angle. -->
  <arg name="seed" default="-1" doc="Seed of the throws; -1: random."/>
  <arg name="distance_only" default="false" doc="The mode until ball_traj asks: distance alone."/>
  <arg name="real_time" default="false" doc="Play each move at wall speed."/>
  <arg name="gui" default="false" doc="Open PyBullet's GUI (needs a DISPLAY)."/>
  <arg name="rviz" default="false" doc="Open RViz (needs a DISPLAY)."/>
  <include file="$(find ur10_catch)/launch/coursework.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="distance_only" value="$(arg distance_only)"/>
    <arg name="real_time" value="$(arg real_time)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>
