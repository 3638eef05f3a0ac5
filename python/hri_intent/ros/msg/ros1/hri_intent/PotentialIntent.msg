# One person's potential intent of interaction in one frame (hri_intent,
# thesis Sec. 3.3): the three modality scores, their fusion and the decision.
Header header
string person_id      # the ROS4HRI person id, as in /humans/persons/<id>/
float32 gaze          # modality scores in [0, 1]; NaN when not measured
float32 head
float32 posture
float32 fused         # fused score in [0, 1]; NaN when nothing was measured
bool potential_intent # fused >= the bundle's threshold
bool gaze_measured
bool head_measured
bool posture_measured
float32 gaze_distance_m # how far from the camera the gaze ray passes (m); NaN when not measured
