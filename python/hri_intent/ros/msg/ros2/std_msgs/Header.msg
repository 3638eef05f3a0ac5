# ROS 2 std_msgs/Header (no seq, unlike ROS 1)
builtin_interfaces/Time stamp
string frame_id
