#include "hri_intent/head_pose.hpp"

#include <cmath>

#include "hri_intent/rotation.hpp"

namespace hri_intent {

static Mat3 thesis_orientation(const Mat3& head_rotation) {
  if (!is_rotation(head_rotation, 1e-5))
    throw InvalidArgument("head rotation must be a proper rotation matrix (finite, R^T R = I, det = +1)");
  const Vec3 a = openface_angles_from_rotation(head_rotation);
  return openface_to_thesis_orientation(a.x(), a.y(), a.z());
}

static Vec3 aligned_angles(const Vec3& p, const Mat3& Rh, Alignment alignment) {
  if (alignment == Alignment::Published) {
    const ThesisAlignment a = thesis_alignment(p);
    return euler_from_matrix_thesis(a.Rp * a.Rt * Rh);
  }
  return euler_from_matrix_thesis(look_at_alignment(p).transpose() * Rh);
}

Vec3 thesis_head_angles(const Vec3& p, const Mat3& head_rotation, Alignment alignment) {
  return aligned_angles(p, thesis_orientation(head_rotation), alignment);
}

Vec3 thesis_head_angles_openface(const Vec3& T_mm, const Vec3& R_rad, Alignment alignment) {
  if (!T_mm.allFinite() || !R_rad.allFinite()) throw InvalidArgument("OpenFace pose must be finite");
  return aligned_angles(T_mm / 1000.0, openface_to_thesis_orientation(R_rad.x(), R_rad.y(), R_rad.z()),
                        alignment);
}

static Vec2 yaw_pitch(const Vec3& f) {
  // Frontal is f = (0, 0, -1); yaw from rot_y(psi) * (0,0,-1) = (-sin psi, 0, -cos psi).
  return Vec2(std::atan2(-f.x(), -f.z()), std::atan2(f.y(), std::hypot(f.x(), f.z())));
}

Vec2 face_direction_angles(const Vec3& p, const Vec3& forward) {
  if (!forward.allFinite() || forward.norm() < 1e-12)
    throw InvalidArgument("face forward direction must be finite and non-zero");
  return yaw_pitch(look_at_alignment(p).transpose() * forward.normalized());
}

Vec2 face_direction_angles_from_thesis(const Vec3& a) {
  if (!a.allFinite()) throw InvalidArgument("thesis head angles must be finite");
  const Mat3 R = rot_z(a.z()) * rot_y(a.y()) * rot_x(a.x());
  return yaw_pitch(R.col(2));
}

}  // namespace hri_intent
