// Head-pose features (thesis Sec. 3.3.1). Camera frame: x right, y down,
// z forward, metres; head rotation in OpenFace's convention (rotation.hpp).
#pragma once

#include "hri_intent/common.hpp"

namespace hri_intent {

/// How the camera is turned to point at the head before the head rotation is read.
enum class Alignment {
  Published,  ///< the published code: R = Rp * Rt * Rh (an off-axis head facing the camera reads
              ///< about twice its bearing off frontal; exact reproduction of the thesis data)
  LookAt,     ///< the thesis's intent: R = Ra^T * Rh with Ra = look_at_alignment (frontal at any bearing)
};

/// Thesis head-pose features (x_angle, y_angle, z_angle), radians, as in
/// `head_pose/fit_headpose*.csv`: the Euler angles (euler_from_matrix_thesis)
/// of the thesis-convention orientation Rh after the camera alignment.
/// A frontal face on the optical axis gives (pi, 0, pi) (mod 2 pi).
Vec3 thesis_head_angles(const Vec3& head_position_m, const Mat3& head_rotation,
                        Alignment alignment = Alignment::Published);

/// Same, straight from one OpenFace 2 CSV row: pose_Tx/Ty/Tz in mm, pose_Rx/Ry/Rz in rad.
Vec3 thesis_head_angles_openface(const Vec3& pose_T_mm, const Vec3& pose_R_rad,
                                 Alignment alignment = Alignment::Published);

/// Wrap-safe head-pose features: yaw and pitch (radians) of the face's
/// forward axis relative to the head-to-camera line, in the frame of
/// look_at_alignment. (0, 0) = the face points at the camera from any
/// position; yaw > 0 = head turned by a positive rotation about the camera's
/// y axis; pitch > 0 = face turned down. Yaw in (-pi, pi] wraps only behind the head.
Vec2 face_direction_angles(const Vec3& head_position_m, const Vec3& face_forward_dir);

/// Wrap-safe features from thesis features: reads the forward axis as the
/// third column of R = Rz(z) Ry(y) Rx(x) (the aligned Rh). Used to train the
/// wrap-safe classifier on the thesis head-pose tables.
Vec2 face_direction_angles_from_thesis(const Vec3& thesis_angles);

}  // namespace hri_intent
