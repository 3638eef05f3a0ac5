# hri_msgs/NormalizedPointOfInterest2D as in the ROS 1 (noetic) release of
# ros4hri/hri_msgs: an image point, x and y normalised to [0, 1] by the image
# width and height ((0, 0) top left), c a confidence in [0, 1].
float32 x
float32 y
float32 c
