// Rotations in the camera frame (x right, y down, z forward, metres, radians).
#pragma once

#include "hri_intent/common.hpp"

namespace hri_intent {

/// Right-handed rotation about x / y / z by `angle_rad`.
Mat3 rot_x(double angle_rad);
Mat3 rot_y(double angle_rad);
Mat3 rot_z(double angle_rad);

/// Rodrigues: rotation vector (axis * angle, rad) -> matrix.
Mat3 axis_angle_to_matrix(const Vec3& rotvec);
/// Matrix -> rotation vector with angle in [0, pi]; stable near 0 and pi.
/// @throws InvalidArgument if `R` is not a rotation (|R^T R - I| > 1e-6 or det < 0).
Vec3 matrix_to_axis_angle(const Mat3& R);
/// Unit quaternion (x, y, z, w) -> matrix; the quaternion is normalised first.
/// @throws InvalidArgument on a zero or non-finite quaternion.
Mat3 quaternion_to_matrix(double x, double y, double z, double w);

/// The Euler extraction the thesis uses (eq. 3.6, published code):
/// x = atan2(R21, R22), y = atan2(-R20, hypot(R00, R10)), z = atan2(R10, R00),
/// i.e. R = Rz(z) * Ry(y) * Rx(x); in the gimbal-lock case (hypot < 1e-6)
/// x = atan2(-R12, R11), z = 0.
Vec3 euler_from_matrix_thesis(const Mat3& R);

/// The camera-to-head alignment of the thesis (Sec. 3.3.1) as the published
/// code forms it: pan p = atan(x / z), Rp = rot_y(p); z' = z / cos(p),
/// tilt t = atan(y / z'), Rt = rot_x(t). Head position in metres, z > 0.
struct ThesisAlignment {
  double pan_rad;
  double tilt_rad;
  Mat3 Rp;
  Mat3 Rt;
};
/// @throws InvalidArgument if the position is not finite or z <= 0.
ThesisAlignment thesis_alignment(const Vec3& head_position_m);

/// A rotation Ra whose z axis points from the camera centre to the head
/// (Ra * e_z = p / |p|), with no roll: Ra = rot_y(atan2(x, z)) * rot_x(-atan2(y, hypot(x, z))).
/// Vectors are brought into the head-aligned frame by Ra^T.
/// @throws InvalidArgument if the position is not finite or z <= 0.
Mat3 look_at_alignment(const Vec3& head_position_m);

/// Head rotation convention of this library (OpenFace 2's): R maps head-model
/// axes to the camera frame, a face looking straight into the camera has R = I
/// and the face's forward direction (out of the face) is -R * e_z.
/// OpenFace writes pose_Rx, pose_Ry, pose_Rz with R = Rx * Ry * Rz.
Mat3 openface_rotation(double rx_rad, double ry_rad, double rz_rad);
/// Inverse of openface_rotation: (rx, ry, rz) with ry in [-pi/2, pi/2].
Vec3 openface_angles_from_rotation(const Mat3& R);
/// The face's forward direction -R * e_z (unit, camera frame).
Vec3 face_forward(const Mat3& head_rotation);

/// The head orientation the thesis data were recorded with: the openface2_ros
/// wrapper turned OpenFace's angles into Rh = rot_y(pi) * rot_z(-Rz) * rot_y(Ry) * rot_x(-Rx).
/// A face looking straight into the camera has Rh = rot_y(pi), which puts the
/// thesis features of a frontal face next to the +-pi wrap of x and z.
Mat3 openface_to_thesis_orientation(double rx_rad, double ry_rad, double rz_rad);

/// True if R is a proper rotation within `tol`.
bool is_rotation(const Mat3& R, double tol = 1e-6);

}  // namespace hri_intent
