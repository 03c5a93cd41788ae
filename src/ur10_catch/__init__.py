"""ur10_catch: a simulated UR10 that catches an unseen thrown object from two error numbers.

The core (this package, except ``ur10_catch.ros``) is plain Python over numpy, scipy and pybullet and
never imports rospy; ``ur10_catch.ros`` adapts it to ROS 1.
"""

import os

__version__ = "0.1.0"

# BLAS on one thread unless the environment says otherwise, set before numpy loads it (so import ur10_catch
# first). A threaded OpenBLAS (Debian's numpy links openblas-pthread) splits some sums between threads and
# rounds their last bits by the thread count, so the same seed gave other moves in a bench worker with one
# thread (Ray's) than with two; and the arrays here are small, so the threads bought nothing.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
