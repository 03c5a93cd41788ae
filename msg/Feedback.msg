# The simulation's feedback after every change (a move, a new throw, a catch), stamped, for rosbag and
# plotting; the plain topics (/distance_error, /angular_error, /caught, /throw_id, /ee_pose) stay.
std_msgs/Header header        # stamp: when the change was made; frame_id: "base" (tool_pose's frame)
uint32 throw_id               # throws drawn so far, as on /throw_id
float64 distance_error        # m, as on /distance_error
float64 angular_error         # deg, as on /angular_error
bool caught                   # both errors under their thresholds, as on /caught
geometry_msgs/Pose tool_pose  # tool0 in base, as on /ee_pose
