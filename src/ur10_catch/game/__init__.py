"""The catching game over the robot: throws, the errors and the catch rule, the profiles (throw model + errors),
the World (arm + current throw + counters; every move ends in its checked plan), reach, the Arm interface, the
runner."""
