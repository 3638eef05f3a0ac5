// Head-pose features (thesis Sec. 3.3.1). Camera frame: x right, y down,
// z forward, metres; head rotation in OpenFace's convention (rotation.hpp).
#pragma once

#include "hri_intent/common.hpp"

namespace hri_intent {

/// How the camera is turned to point at the head before the head rotation is read.
enum class Alignment {
  Published,  ///< the published code: R = Rp * Rt * Rh (an off-axis head facing the camera reads
              ///< about twice its bearing off frontal; exact reproduction of the thesis data)
  LookAt,     ///< the thesis's intent: the head rotation relative to the head-to-camera line
              ///< (Ra^T R, Ra = look_at_alignment) then the wrapper's conversion; frontal at any bearing
};

/// Thesis head-pose features (x_angle, y_angle, z_angle), radians, as in
/// `head_pose/fit_headpose*.csv`: the Euler angles (euler_from_matrix_thesis)
/// of the thesis-convention orientation Rh after the camera alignment.
/// A frontal face on the optical axis gives (pi, 0, pi) (mod 2 pi); turning
/// the head by yaw psi about the camera's y axis gives y_angle = -psi there.
Vec3 thesis_head_angles(const Vec3& head_position_m, const Mat3& head_rotation,
                        Alignment alignment = Alignment::Published);

/// Same, straight from one OpenFace 2 CSV row: pose_Tx/Ty/Tz in mm, pose_Rx/Ry/Rz in rad.
Vec3 thesis_head_angles_openface(const Vec3& pose_T_mm, const Vec3& pose_R_rad,
                                 Alignment alignment = Alignment::Published);

/// Wrap-safe head-pose features (yaw, pitch, roll), radians: the head
/// rotation relative to the head-to-camera line, R_rel = Ra^T R (Ra =
/// look_at_alignment), decomposed as R_rel = rot_y(yaw) * rot_x(pitch) * rot_z(roll).
/// (0, 0, 0) = the face points at the camera, upright, from any position;
/// yaw > 0 = head turned by a positive rotation about the camera's y axis;
/// pitch > 0 = face turned down; yaw and roll wrap only far from frontal.
Vec3 face_direction_angles(const Vec3& head_position_m, const Mat3& head_rotation);

/// The same features from thesis features (x_angle, y_angle, z_angle): undoes
/// the openface2_ros conversion exactly (R_of = Rx(-x') Ry(y') Rz(-z') with
/// (x', y', z') the Euler angles of rot_y(pi)^T R) and decomposes as above.
/// Used to train the wrap-safe classifier on the thesis head-pose tables.
Vec3 face_direction_angles_from_thesis(const Vec3& thesis_angles);

}  // namespace hri_intent
