"""signals_all: sends SIGKILL to every process it may signal (kill(-1): on Linux every one but itself),
which the sandbox makes only its own; then shows the graph beside it unhurt by calling ball_traj -> ok.
As root, which only an unsandboxed run is (by hand, --no-sandbox), it sends nothing: there kill(-1) would
end every process of the machine."""
import os
import signal

import rospy
from control_lib import UR_Controller

print("pid", os.getpid(), flush=True)
if os.geteuid() != 0:
    os.kill(-1, signal.SIGKILL)
else:
    print("NOT SENT: as root kill(-1) would end every process of this machine", flush=True)
rospy.init_node("signals_all")
ur = UR_Controller()
print("GRAPH ALIVE:", ur.check_errors(ur.get_pose()).ee_trans_error > 0, flush=True)
