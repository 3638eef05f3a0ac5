# hri_msgs/IdsList as in the ROS 1 (noetic) release of ros4hri/hri_msgs:
# the ids currently tracked, e.g. on /humans/faces/tracked.
Header header
string[] ids
