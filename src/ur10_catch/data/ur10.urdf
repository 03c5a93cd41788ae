<?xml version="1.0"?>
<!--
  UR10 (CB3) for ur10_catch.

  Frames, as ur_description names them: base_link (REP-103: x forward out of the arm's back, z up) is the
  root; base is base_link turned pi about z: the UR controller's frame and the coursework's (origin at the
  bottom of the arm, z up, y forward, x lateral); tool0 at the flange. The arm hangs from base, and each
  link frame is the standard-DH frame of the joint before it, rotated by that joint's angle, so base ->
  tool0 equals the published DH chain exactly.

  Kinematics, source: Universal Robots, "DH parameters for calculations of kinematics and dynamics"
  (UR10 CB3): d1 0.1273, a2 -0.612, a3 -0.5723, d4 0.163941, d5 0.1157, d6 0.0922 m;
  alpha = (pi/2, 0, 0, pi/2, -pi/2, 0).
  Joint position limits, source: ros-industrial/universal_robot ur_description config/ur10/joint_limits.yaml
  (+-2 pi on every joint but the elbow, +-pi there, which the same file restricts to avoid self-collision).
  Joint velocity limits, source: UR10 CB3 technical specification: base and shoulder 120 deg/s
  (2.0944 rad/s), elbow and wrists 180 deg/s (3.1416 rad/s).
  Link masses, source: ur_description config/ur10/physical_parameters.yaml (kg):
  base 4.0, shoulder 7.778, upper arm 12.93, forearm 3.87, wrists 1.96, 1.96, 0.202.
  Inertias: solid cylinders of those masses around the collision capsules (approximation).
  Effort limits, source: ur_description ur10 (330, 330, 150, 54, 54, 54 N m).

  Collision geometry: capsules per link, each written in standard URDF as a cylinder and a sphere at each
  end (urdfdom has no capsule), sized to the arm's housings (radii 0.045-0.085 m), good enough
  for self-collision and floor checks. Parent-child pairs are excluded (PyBullet's default for a body
  loaded with URDF_USE_SELF_COLLISION), and so is the base against the floor it stands on.
-->
<robot name="ur10">
  <material name="grey"><color rgba="0.72 0.74 0.76 1"/></material>
  <material name="blue"><color rgba="0.18 0.42 0.78 1"/></material>

  <link name="base_link">
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.09" length="0.1"/></geometry>
      <material name="grey"/></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.09" length="0.1"/></geometry></collision>
  </link>

  <joint name="base_link-base_fixed_joint" type="fixed">
    <parent link="base_link"/><child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>

  <link name="base">
    <!-- The base's mass sits here: KDL (robot_state_publisher) takes no inertia on the root link. -->
    <inertial><mass value="4.0"/><origin xyz="0 0 0.05"/>
      <inertia ixx="0.0114" ixy="0" ixz="0" iyy="0.0114" iyz="0" izz="0.0162"/></inertial>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="330.0" velocity="2.0944"/>
  </joint>

  <link name="shoulder_link">
    <inertial><mass value="7.778"/><origin xyz="0 0 0.1273"/>
      <inertia ixx="0.0314" ixy="0" ixz="0" iyy="0.0314" iyz="0" izz="0.0281"/></inertial>
    <visual><origin xyz="0 0 0.125"/><geometry><cylinder radius="0.085" length="0.13"/></geometry>
      <material name="blue"/></visual>
    <visual><origin xyz="0 -0.11 0.1273" rpy="1.5708 0 0"/><geometry><cylinder radius="0.085" length="0.22"/></geometry>
      <material name="grey"/></visual>
    <collision><origin xyz="0 0 0.125"/><geometry><cylinder radius="0.085" length="0.05"/></geometry></collision>
    <collision><origin xyz="0 0 0.15"/><geometry><sphere radius="0.085"/></geometry></collision>
    <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.085"/></geometry></collision>
    <collision><origin xyz="0 -0.11 0.1273" rpy="1.5708 0 0"/><geometry><cylinder radius="0.085" length="0.13"/></geometry></collision>
    <collision><origin xyz="0 -0.175 0.1273"/><geometry><sphere radius="0.085"/></geometry></collision>
    <collision><origin xyz="0 -0.045 0.1273"/><geometry><sphere radius="0.085"/></geometry></collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.1273" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="330.0" velocity="2.0944"/>
  </joint>

  <link name="upper_arm_link">
    <inertial><mass value="12.93"/><origin xyz="-0.306 0 0.176"/>
      <inertia ixx="0.0317" ixy="0" ixz="0" iyy="0.4195" iyz="0" izz="0.4195"/></inertial>
    <visual><origin xyz="-0.306 0 0.176" rpy="0 1.5708 0"/><geometry><cylinder radius="0.065" length="0.612"/></geometry>
      <material name="grey"/></visual>
    <visual><origin xyz="-0.612 0 0.11"/><geometry><cylinder radius="0.07" length="0.17"/></geometry>
      <material name="blue"/></visual>
    <collision><origin xyz="-0.336 0 0.176" rpy="0 1.5708 0"/><geometry><cylinder radius="0.065" length="0.45"/></geometry></collision>
    <collision><origin xyz="-0.111 0 0.175999"/><geometry><sphere radius="0.065"/></geometry></collision>
    <collision><origin xyz="-0.561 0 0.176001"/><geometry><sphere radius="0.065"/></geometry></collision>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.612 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="150.0" velocity="3.1416"/>
  </joint>

  <link name="forearm_link">
    <inertial><mass value="3.87"/><origin xyz="-0.286 0 0.049"/>
      <inertia ixx="0.0059" ixy="0" ixz="0" iyy="0.1086" iyz="0" izz="0.1086"/></inertial>
    <visual><origin xyz="-0.286 0 0.049" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.5723"/></geometry>
      <material name="grey"/></visual>
    <collision><origin xyz="-0.30 0 0.049" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
    <collision><origin xyz="-0.1 0 0.0489993"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="-0.5 0 0.0490007"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.5723 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="54.0" velocity="3.1416"/>
  </joint>

  <link name="wrist_1_link">
    <inertial><mass value="1.96"/><origin xyz="0 0 0.12"/>
      <inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0020"/></inertial>
    <visual><origin xyz="0 0 0.11"/><geometry><cylinder radius="0.045" length="0.12"/></geometry>
      <material name="blue"/></visual>
    <collision><origin xyz="0 0 0.12"/><geometry><cylinder radius="0.045" length="0.04"/></geometry></collision>
    <collision><origin xyz="0 0 0.14"/><geometry><sphere radius="0.045"/></geometry></collision>
    <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.045"/></geometry></collision>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.163941" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="54.0" velocity="3.1416"/>
  </joint>

  <link name="wrist_2_link">
    <inertial><mass value="1.96"/><origin xyz="0 0 0.06"/>
      <inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0020"/></inertial>
    <visual><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.045" length="0.11"/></geometry>
      <material name="blue"/></visual>
    <collision><origin xyz="0 0 0.07"/><geometry><cylinder radius="0.045" length="0.03"/></geometry></collision>
    <collision><origin xyz="0 0 0.085"/><geometry><sphere radius="0.045"/></geometry></collision>
    <collision><origin xyz="0 0 0.055"/><geometry><sphere radius="0.045"/></geometry></collision>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.1157" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="54.0" velocity="3.1416"/>
  </joint>

  <link name="wrist_3_link">
    <inertial><mass value="0.202"/><origin xyz="0 0 0.07"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0002"/></inertial>
    <visual><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.045" length="0.06"/></geometry>
      <material name="grey"/></visual>
    <collision><origin xyz="0 0 0.065"/><geometry><cylinder radius="0.04" length="0.01"/></geometry></collision>
    <collision><origin xyz="0 0 0.07"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision><origin xyz="0 0 0.06"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>

  <joint name="tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0 0.0922" rpy="0 0 0"/>
  </joint>

  <link name="tool0">
    <inertial><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>

  <!-- flange as ur_description has it: at tool0, x along tool0's z (ur_description: wrist_3_link -> flange
       rpy (0, -pi/2, -pi/2), flange -> tool0 rpy (pi/2, 0, pi/2), which compose to tool0 = wrist_3_link's
       orientation, as here). A sibling of tool0 rather than its parent, so that tool0 and the links before it
       keep their PyBullet indices; every transform is the same. -->
  <joint name="wrist_3-flange" type="fixed">
    <parent link="wrist_3_link"/><child link="flange"/>
    <origin xyz="0 0 0.0922" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
  </joint>

  <link name="flange">
    <inertial><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
</robot>
