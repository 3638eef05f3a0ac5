// Eye gaze (thesis Sec. 3.3.2): where the line of sight meets the plane of
// the robot's camera, and the score mapping around the looking threshold.
#pragma once

#include "hri_intent/common.hpp"

namespace hri_intent {

/// The gaze point on the "robot plane": the plane through the camera centre
/// perpendicular to the head-to-camera line (for a head on the optical axis,
/// the image plane z = 0, at the head's depth from the person). Coordinates
/// (x_m, y_m) in the frame of look_at_alignment (x right, y down, metres);
/// distance_m = hypot(x_m, y_m). A line of sight that never reaches the plane
/// (pointing away from the robot) has hits_plane = false and distance_m = +inf.
struct GazePoint {
  double x_m;
  double y_m;
  double distance_m;
  bool hits_plane;
};

/// @param head_position_m head centre, camera frame, z > 0
/// @param gaze_dir line of sight (any non-zero length), camera frame
/// @throws InvalidArgument on non-finite input, z <= 0 or a zero direction
GazePoint gaze_point(const Vec3& head_position_m, const Vec3& gaze_dir);

/// Whether the eye vectors are read (line_of_sight's rule): `eyes_valid`, `use_eyes`, the head nearer
/// than `eye_max_distance_m` and both vectors finite with a mean that is not zero.
bool eyes_read(const Vec3& head_position_m, const Vec3& gaze_left, const Vec3& gaze_right, bool eyes_valid,
               bool use_eyes, double eye_max_distance_m);

/// The direction used for the gaze (thesis: mean of the eye vectors near the
/// robot, the face direction beyond `eye_max_distance_m`). `eyes_valid` says
/// both eye vectors are usable. Returns the unit direction in the camera frame.
Vec3 line_of_sight(const Vec3& head_position_m, const Vec3& face_forward_dir, const Vec3& gaze_left,
                   const Vec3& gaze_right, bool eyes_valid, bool use_eyes, double eye_max_distance_m);

/// Angle (rad, [0, pi]) between the mean of the two eye vectors and the line from the head at
/// `head_position_m` to the camera: 0 = eye contact. NaN for non-finite input or a zero mean.
double eye_off_camera_rad(const Vec3& head_position_m, const Vec3& gaze_left, const Vec3& gaze_right);

/// Eye-contact score of eyes measured `angle_rad` off the camera: 1 / (1 + exp((angle - aside) / width)),
/// 0.5 at `aside_rad` (the fusion's veto, IntentModel::eye_aside_rad; calibrated on eyes of known gaze:
/// experiments/eye_gaze_calibration.py). An infinite `aside_rad` gives 1; NaN angle gives NaN.
/// @throws InvalidArgument unless aside_rad > 0 and width_rad > 0.
double eye_contact_score(double angle_rad, double aside_rad, double width_rad);

/// Thesis score mapping (published code): d clipped to [0, 1];
/// d <= t -> 0.5 + 0.5 (t - d) / t, else 0.5 (1 - d) / (1 - t). +inf -> 0.
/// @throws InvalidArgument unless 0 < t < 1; a NaN distance gives NaN.
double gaze_score(double distance_m, double threshold_m);

}  // namespace hri_intent
