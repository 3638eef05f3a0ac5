#include "hri_intent/posture.hpp"

#include <cmath>
#include <limits>

namespace hri_intent {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool joint_xy(const double* joints, int j, double min_conf, Vec2& out) {
  const double* p = joints + 3 * j;
  if (!joint_present(p, min_conf)) return false;
  out = Vec2(p[0], p[1]);
  return true;
}
}  // namespace

double shoulder_width_px(const double* joints, double min_conf) {
  Vec2 r, l;
  if (!joint_xy(joints, body25::kRShoulder, min_conf, r) || !joint_xy(joints, body25::kLShoulder, min_conf, l))
    return kNaN;
  return std::abs(r.x() - l.x());
}

bool seen_from_back(const double* joints, double min_conf) {
  Vec2 r, l, tmp;
  if (joint_xy(joints, body25::kRShoulder, min_conf, r) && joint_xy(joints, body25::kLShoulder, min_conf, l) &&
      r.x() > l.x())
    return true;
  const bool face = joint_xy(joints, body25::kNose, min_conf, tmp) || joint_xy(joints, body25::kREye, min_conf, tmp) ||
                    joint_xy(joints, body25::kLEye, min_conf, tmp);
  const bool ear = joint_xy(joints, body25::kREar, min_conf, tmp) || joint_xy(joints, body25::kLEar, min_conf, tmp);
  return !face && ear;
}

double shoulder_width_ratio(const double* joints, double min_conf) {
  Vec2 r, l, neck, hip, rh, lh;
  if (!joint_xy(joints, body25::kRShoulder, min_conf, r) || !joint_xy(joints, body25::kLShoulder, min_conf, l))
    return kNaN;
  if (!joint_xy(joints, body25::kNeck, min_conf, neck)) neck = 0.5 * (r + l);
  if (!joint_xy(joints, body25::kMidHip, min_conf, hip)) {
    if (!joint_xy(joints, body25::kRHip, min_conf, rh) || !joint_xy(joints, body25::kLHip, min_conf, lh)) return kNaN;
    hip = 0.5 * (rh + lh);
  }
  const double torso = (neck - hip).norm();
  if (!(torso > 1e-9)) return kNaN;
  const double ratio = std::abs(r.x() - l.x()) / torso;
  return seen_from_back(joints, min_conf) ? -ratio : ratio;
}

}  // namespace hri_intent
