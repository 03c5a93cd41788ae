"""The robot: the UR10's numbers and kinematics, poses and rotations, time-parameterised motion, the motion rules
of URSim, and the one PyBullet wrapper. Knows nothing of throws or catching."""
