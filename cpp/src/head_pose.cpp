#include "hri_intent/head_pose.hpp"

#include <cmath>

#include "hri_intent/rotation.hpp"

namespace hri_intent {

static void check_rotation(const Mat3& R) {
  if (!is_rotation(R, 1e-5))
    throw InvalidArgument("head rotation must be a proper rotation matrix (finite, R^T R = I, det = +1)");
}

// The openface2_ros orientation of an OpenFace-convention rotation.
static Mat3 thesis_orientation(const Mat3& head_rotation) {
  const Vec3 a = openface_angles_from_rotation(head_rotation);
  return openface_to_thesis_orientation(a.x(), a.y(), a.z());
}

Vec3 thesis_head_angles(const Vec3& p, const Mat3& head_rotation, Alignment alignment) {
  check_rotation(head_rotation);
  if (alignment == Alignment::Published) {
    const ThesisAlignment a = thesis_alignment(p);
    return euler_from_matrix_thesis(a.Rp * a.Rt * thesis_orientation(head_rotation));
  }
  // Align first (in OpenFace's convention), then apply the wrapper's conversion:
  // a face looking at the camera reads frontal (pi, 0, pi) from any position.
  return euler_from_matrix_thesis(thesis_orientation(look_at_alignment(p).transpose() * head_rotation));
}

Vec3 thesis_head_angles_openface(const Vec3& T_mm, const Vec3& R_rad, Alignment alignment) {
  if (!T_mm.allFinite() || !R_rad.allFinite()) throw InvalidArgument("OpenFace pose must be finite");
  const Vec3 p = T_mm / 1000.0;
  if (alignment == Alignment::Published) {
    // Exactly the published chain: wrapper orientation from the raw angles, then Rp Rt.
    const ThesisAlignment a = thesis_alignment(p);
    return euler_from_matrix_thesis(a.Rp * a.Rt * openface_to_thesis_orientation(R_rad.x(), R_rad.y(), R_rad.z()));
  }
  return thesis_head_angles(p, openface_rotation(R_rad.x(), R_rad.y(), R_rad.z()), alignment);
}

// R_rel = rot_y(yaw) rot_x(pitch) rot_z(roll); the forward axis -R_rel e_z =
// (-cos p sin y, sin p, -cos p cos y) gives yaw and pitch, the rest is roll.
static Vec3 yaw_pitch_roll(const Mat3& R_rel) {
  const Vec3 f = -R_rel.col(2);
  const double yaw = std::atan2(-f.x(), -f.z());
  const double pitch = std::atan2(f.y(), std::hypot(f.x(), f.z()));
  const Mat3 Rz = (rot_y(yaw) * rot_x(pitch)).transpose() * R_rel;
  return Vec3(yaw, pitch, std::atan2(Rz(1, 0), Rz(0, 0)));
}

Vec3 face_direction_angles(const Vec3& p, const Mat3& head_rotation) {
  check_rotation(head_rotation);
  return yaw_pitch_roll(look_at_alignment(p).transpose() * head_rotation);
}

Vec3 face_direction_angles_from_thesis(const Vec3& a) {
  if (!a.allFinite()) throw InvalidArgument("thesis head angles must be finite");
  const Mat3 R = rot_z(a.z()) * rot_y(a.y()) * rot_x(a.x());
  // Rh = rot_y(pi) Rz(-rz) Ry(ry) Rx(-rx): the ZYX angles of rot_y(pi)^T Rh are (-rx, ry, -rz).
  const Vec3 e = euler_from_matrix_thesis(rot_y(kPi).transpose() * R);
  return yaw_pitch_roll(openface_rotation(-e.x(), e.y(), -e.z()));
}

}  // namespace hri_intent
