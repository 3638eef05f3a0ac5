# hri_msgs/IdsList as in the ROS 2 release of ros4hri/hri_msgs:
# the ids currently tracked, e.g. on /humans/faces/tracked.
std_msgs/Header header
string[] ids
