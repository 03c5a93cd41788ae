"""A complete student strategy: hand down, then a shrinking pattern search on x, y, z, then on the angles.

Run in-process:  build/venv/bin/python examples/my_strategy.py
Over ROS (with launch/sim.launch running):  build/venv/bin/python examples/my_strategy.py --ros
"""

import sys

from ur10_catch.strategies.base import Strategy

HAND_DOWN = [-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]  # joints (rad): tool0 +z pointing down


class PatternSearch(Strategy):
    name = "pattern_search"

    def catch(self, arm):
        arm.move_joints(HAND_DOWN)               # falling objects fly mostly downward: start hand down
        while True:                              # the runner's move budget ends a hopeless throw
            for step in (0.2, 0.1, 0.05, 0.02, 0.01):            # m
                for axis in "xyz":
                    self.try_both_ways(arm, arm.move_relative, axis, step, which=0)
            for step in (0.1, 0.05, 0.02):                       # rad
                for dimension in ("roll", "pitch", "yaw"):
                    self.try_both_ways(arm, arm.rotate_relative, dimension, step, which=1)

    @staticmethod
    def try_both_ways(arm, move, axis, step, which):
        """Try +step then -step; keep one that lowers error ``which`` (0: distance, 1: angle), else go back."""
        before, offset = arm.errors()[which], 0.0
        for target in (step, -step):
            if move(axis, target - offset).success:
                offset = target
                if arm.errors()[which] < before:
                    return
        if offset:
            move(axis, -offset)


if __name__ == "__main__":
    from ur10_catch.runner import run_throws, summary_line

    if "--ros" in sys.argv:
        import rospy

        from ur10_catch.ros.arm_client import RosArm

        rospy.init_node("pattern_search")
        arm = RosArm()
    else:
        from ur10_catch.arm import InProcessArm
        from ur10_catch.config import SimConfig
        from ur10_catch.world import World

        arm = InProcessArm(World(SimConfig(seed=1)))
    records = run_throws(PatternSearch(), arm, throws=5, max_moves=300)
    print(summary_line(records))
