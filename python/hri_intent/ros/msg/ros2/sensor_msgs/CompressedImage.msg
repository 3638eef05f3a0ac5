# ROS 2 sensor_msgs/CompressedImage: a JPEG or PNG file's bytes.
std_msgs/Header header
string format
uint8[] data
