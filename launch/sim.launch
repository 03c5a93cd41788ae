<launch>
  <!-- The simulation alone: a PyBullet UR10 with a hidden throw, driven through services. -->
  <arg name="gui" default="false" doc="Open PyBullet's GUI (needs a DISPLAY; headless otherwise)."/>
  <arg name="real_time" default="false" doc="Animate each move at its real duration in the GUI."/>
  <arg name="seed" default="-1" doc="Seed of the throws; the same seed gives the same throws. -1: random."/>
  <arg name="publish_rate" default="10.0" doc="Rate (Hz) at which the latched state topics are republished."/>
  <arg name="catch_pause" default="1.0" doc="Pause (s) after a catch before the next throw is drawn."/>
  <arg name="reveal_throw" default="false" doc="Publish the hidden throw on /debug/throw (teaching and tests only)."/>
  <arg name="distance_threshold" default="0.05" doc="Caught when the distance error (m) is below this ..."/>
  <arg name="angle_threshold" default="5.0" doc="... and the angular error (deg) is below this, at once."/>
  <arg name="throw_x_range" default="[-0.2, 0.2]" doc="Launch point x range (m, base_link)."/>
  <arg name="throw_y_range" default="[0.3, 0.7]" doc="Launch point y range (m, forward)."/>
  <arg name="throw_z_range" default="[1.3, 1.7]" doc="Launch point z range (m, up)."/>
  <arg name="speed_range" default="[0.1, 1.5]" doc="Launch speed range (m/s)."/>
  <arg name="down_angle_range" default="[0.0, 45.0]" doc="Launch angle below horizontal (deg)."/>
  <arg name="lateral_angle_range" default="[-15.0, 15.0]" doc="Heading about +z from +y (deg)."/>
  <arg name="gravity" default="9.81" doc="Gravity (m/s^2); no drag."/>

  <node name="throw_sim" pkg="ur10_catch" type="throw_sim.py" output="screen" required="true">
    <param name="gui" value="$(arg gui)"/>
    <param name="real_time" value="$(arg real_time)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_rate" value="$(arg publish_rate)"/>
    <param name="catch_pause" value="$(arg catch_pause)"/>
    <param name="reveal_throw" value="$(arg reveal_throw)"/>
    <param name="distance_threshold" value="$(arg distance_threshold)"/>
    <param name="angle_threshold" value="$(arg angle_threshold)"/>
    <param name="gravity" value="$(arg gravity)"/>
    <rosparam param="throw_x_range" subst_value="true">$(arg throw_x_range)</rosparam>
    <rosparam param="throw_y_range" subst_value="true">$(arg throw_y_range)</rosparam>
    <rosparam param="throw_z_range" subst_value="true">$(arg throw_z_range)</rosparam>
    <rosparam param="speed_range" subst_value="true">$(arg speed_range)</rosparam>
    <rosparam param="down_angle_range" subst_value="true">$(arg down_angle_range)</rosparam>
    <rosparam param="lateral_angle_range" subst_value="true">$(arg lateral_angle_range)</rosparam>
  </node>
</launch>
