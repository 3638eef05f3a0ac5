#include "hri_intent/gaze.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "hri_intent/rotation.hpp"

namespace hri_intent {

GazePoint gaze_point(const Vec3& p, const Vec3& dir) {
  if (!dir.allFinite() || dir.norm() < 1e-12)
    throw InvalidArgument("gaze_point: gaze direction must be finite and non-zero");
  const Mat3 Ra = look_at_alignment(p);
  const Vec3 g = Ra.transpose() * dir.normalized();
  // In the aligned frame the head sits at (0, 0, r) and the plane is z = 0.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(g.z() < -1e-9)) return GazePoint{kInf, kInf, kInf, false};
  const double s = p.norm() / -g.z();
  const double x = s * g.x(), y = s * g.y();
  return GazePoint{x, y, std::hypot(x, y), true};
}

bool eyes_read(const Vec3& p, const Vec3& left, const Vec3& right, bool eyes_valid, bool use_eyes,
               double eye_max_distance_m) {
  return use_eyes && eyes_valid && p.allFinite() && p.norm() <= eye_max_distance_m && left.allFinite() &&
         right.allFinite() && (left.normalized() + right.normalized()).norm() > 1e-9;
}

Vec3 line_of_sight(const Vec3& p, const Vec3& forward, const Vec3& left, const Vec3& right, bool eyes_valid,
                   bool use_eyes, double eye_max_distance_m) {
  if (eyes_read(p, left, right, eyes_valid, use_eyes, eye_max_distance_m))
    return (left.normalized() + right.normalized()).normalized();
  return forward.normalized();
}

double eye_off_camera_rad(const Vec3& p, const Vec3& left, const Vec3& right) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (!p.allFinite() || !left.allFinite() || !right.allFinite() || p.norm() < 1e-12 || left.norm() < 1e-12 ||
      right.norm() < 1e-12)
    return kNaN;
  const Vec3 mean = left.normalized() + right.normalized();
  if (mean.norm() < 1e-9) return kNaN;
  // atan2 of |a x b| and a . b: accurate near 0, where acos of the dot product is not
  const Vec3 to_camera = -p.normalized();
  const Vec3 g = mean.normalized();
  return std::atan2(g.cross(to_camera).norm(), g.dot(to_camera));
}

double eye_contact_score(double angle_rad, double aside_rad, double width_rad) {
  if (!(aside_rad > 0) || !(width_rad > 0))
    throw InvalidArgument("eye_contact_score: aside and width angles must be > 0");
  if (std::isnan(angle_rad)) return std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(aside_rad)) return 1.0;
  return 1.0 / (1.0 + std::exp((angle_rad - aside_rad) / width_rad));
}

double gaze_score(double d, double t) {
  if (!(t > 0.0 && t < 1.0)) throw InvalidArgument("gaze_score: threshold must be in (0, 1) metres");
  if (std::isnan(d)) return std::numeric_limits<double>::quiet_NaN();
  d = std::min(1.0, std::max(0.0, d));
  return d <= t ? 0.5 + 0.5 * (t - d) / t : 0.5 * (1.0 - d) / (1.0 - t);
}

}  // namespace hri_intent
