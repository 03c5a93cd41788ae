"""The README's own strategy: a random search around the best reading, its step widening on success and
shrinking on failure. Nothing in the package is edited to run it; from this folder (or with it on PYTHONPATH):

  python -m ur10_catch.bench --strategies greedy,my_search:RandomSearch --throws 20
  python -m ur10_catch.bench --strategies my_search:RandomSearch --strategy-options '{step_m: 0.1}'
  PYTHONPATH=$PWD:$PYTHONPATH roslaunch ur10_catch catch.launch strategy:=my_search:RandomSearch throws:=2
"""

import numpy as np
from scipy.spatial.transform import Rotation

from ur10_catch.robot.transforms import Pose
from ur10_catch.strategies.base import Strategy


class RandomSearch(Strategy):
    """Jump to random poses around the best reading so far; widen the step on success, shrink it on failure."""

    def __init__(self, step_m=0.15, step_rad=0.3, seed=0, log=print):
        super().__init__(log)
        self.step_m, self.step_rad, self.seed = step_m, step_rad, seed

    def catch(self, arm):
        rng = np.random.default_rng(self.seed)   # the same draws every throw: a run depends on its throw alone
        best, score, scale = arm.tool_pose(), self.score(arm.feedback()), 1.0
        while True:                               # the runner's move budget ends a hopeless throw
            turn = Rotation.from_rotvec(rng.normal(size=3) * self.step_rad * scale)
            result = arm.move_j_pose(Pose(best.position + rng.normal(size=3) * self.step_m * scale,
                                          (turn * Rotation.from_quat(best.orientation)).as_quat()))
            if result.success and self.score(result.feedback) < score:
                best, score, scale = result.pose, self.score(result.feedback), min(1.0, scale * 1.5)
            else:
                scale = max(0.05, scale * 0.9)

    @staticmethod
    def score(feedback):
        """Both errors in units of their catch thresholds (0.05 m, 5 deg): lower is better."""
        return feedback.distance_error_m / 0.05 + feedback.angular_error_deg / 5.0
