#include "hri_intent/rotation.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace hri_intent {

Mat3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

bool is_rotation(const Mat3& R, double tol) {
  if (!R.allFinite()) return false;
  return (R.transpose() * R - Mat3::Identity()).norm() < tol && R.determinant() > 0;
}

Mat3 axis_angle_to_matrix(const Vec3& rotvec) {
  if (!rotvec.allFinite()) throw InvalidArgument("axis_angle_to_matrix: rotation vector is not finite");
  const double angle = rotvec.norm();
  if (angle < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix();
}

Vec3 matrix_to_axis_angle(const Mat3& R) {
  if (!is_rotation(R)) throw InvalidArgument("matrix_to_axis_angle: not a rotation matrix (R^T R != I or det < 0)");
  // Through the quaternion: well conditioned at every angle, including pi.
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-300) return Vec3::Zero();
  const double angle = 2.0 * std::atan2(s, q.w());
  return v / s * angle;
}

Mat3 quaternion_to_matrix(double x, double y, double z, double w) {
  Eigen::Quaterniond q(w, x, y, z);
  if (!q.coeffs().allFinite() || q.norm() < 1e-12)
    throw InvalidArgument("quaternion_to_matrix: quaternion must be finite and non-zero");
  q.normalize();
  return q.toRotationMatrix();
}

Vec3 euler_from_matrix_thesis(const Mat3& R) {
  const double sy = std::hypot(R(0, 0), R(1, 0));
  if (sy >= 1e-6) {
    return Vec3(std::atan2(R(2, 1), R(2, 2)), std::atan2(-R(2, 0), sy), std::atan2(R(1, 0), R(0, 0)));
  }
  return Vec3(std::atan2(-R(1, 2), R(1, 1)), std::atan2(-R(2, 0), sy), 0.0);
}

static void check_head_position(const Vec3& p, const char* who) {
  if (!p.allFinite() || !(p.z() > 0))
    throw InvalidArgument(std::string(who) +
                          ": head position must be finite with z > 0 (metres, in front of the camera)");
}

ThesisAlignment thesis_alignment(const Vec3& p) {
  check_head_position(p, "thesis_alignment");
  ThesisAlignment a;
  a.pan_rad = std::atan(p.x() / p.z());
  const double z_pan = p.z() / std::cos(a.pan_rad);
  a.tilt_rad = std::atan(p.y() / z_pan);
  a.Rp = rot_y(a.pan_rad);
  a.Rt = rot_x(a.tilt_rad);
  return a;
}

Mat3 look_at_alignment(const Vec3& p) {
  check_head_position(p, "look_at_alignment");
  return rot_y(std::atan2(p.x(), p.z())) * rot_x(-std::atan2(p.y(), std::hypot(p.x(), p.z())));
}

Mat3 openface_rotation(double rx, double ry, double rz) { return rot_x(rx) * rot_y(ry) * rot_z(rz); }

Vec3 openface_angles_from_rotation(const Mat3& R) {
  // R = Rx(a) Ry(b) Rz(c): R02 = sin b, R12 = -sin a cos b, R22 = cos a cos b,
  // R01 = -cos b sin c, R00 = cos b cos c.
  const double sb = std::max(-1.0, std::min(1.0, R(0, 2)));
  const double b = std::asin(sb);
  if (std::abs(sb) < 1.0 - 1e-12) {
    return Vec3(std::atan2(-R(1, 2), R(2, 2)), b, std::atan2(-R(0, 1), R(0, 0)));
  }
  // Gimbal lock: only rx + rz (or rx - rz) is defined; put it all in rx.
  return Vec3(std::atan2(R(2, 1), R(1, 1)), b, 0.0);
}

Vec3 face_forward(const Mat3& head_rotation) { return -head_rotation.col(2).normalized(); }

Mat3 openface_to_thesis_orientation(double rx, double ry, double rz) {
  return rot_y(kPi) * rot_z(-rz) * rot_y(ry) * rot_x(-rx);
}

}  // namespace hri_intent
