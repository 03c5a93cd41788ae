"""Data files the package opens at run time: ur10.urdf, the UR10 (also the ROS package's urdf/ur10.urdf), and
learned_policy.npz, the learned strategy's network (strategies.learned.policy, made by make train)."""
