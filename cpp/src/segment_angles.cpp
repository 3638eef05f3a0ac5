#include "hri_intent/segment_angles.hpp"

#include <algorithm>
#include <cmath>

#include "hri_intent/posture.hpp"

namespace hri_intent {

namespace {
constexpr double kDeg = 180.0 / kPi;

double clamp1(double v) { return std::max(-1.0, std::min(1.0, v)); }

// The published code rounds every angle to 0.01 deg (ties to even, like Python's round).
double published_round(double deg, AngleConvention c) {
  return c == AngleConvention::Published ? std::nearbyint(deg * 100.0) / 100.0 : deg;
}

// Elevation seen from the shoulder: atan(y / |x|), +90 deg = straight down.
double elevation(const Vec2& p, bool published_end) {
  if (p.x() != 0) return std::atan(p.y() / std::abs(p.x()));
  const double down = kPi / 2;
  if (published_end) return p.y() <= 0 ? down : -down;  // the published end-point quirk
  return p.y() <= 0 ? -down : down;
}
}  // namespace

bool head_over_shoulders(const double* j, Vec2& out, double* width) {
  auto has = [&](int i) { return joint_present(j + 3 * i, 0.0); };
  auto xy = [&](int i) { return Vec2(j[3 * i], j[3 * i + 1]); };
  if (!has(body25::kRShoulder) || !has(body25::kLShoulder)) return false;
  Vec2 head;
  if (has(body25::kNose)) head = xy(body25::kNose);
  else if (has(body25::kREye) && has(body25::kLEye)) head = 0.5 * (xy(body25::kREye) + xy(body25::kLEye));
  else if (has(body25::kREar) && has(body25::kLEar)) head = 0.5 * (xy(body25::kREar) + xy(body25::kLEar));
  else return false;
  const double w = (xy(body25::kRShoulder) - xy(body25::kLShoulder)).norm();
  if (!(w > 0)) return false;
  out = head - 0.5 * (xy(body25::kRShoulder) + xy(body25::kLShoulder));
  if (width != nullptr) *width = w;
  return true;
}

bool trunk_vector(const double* j, AngleConvention c, Vec2& out) {
  if (c == AngleConvention::Published) {
    if (!joint_present(j + 3 * body25::kNose, 0.0) || !joint_present(j + 3 * body25::kMidHip, 0.0)) return false;
    out =
        Vec2(j[3 * body25::kNose], j[3 * body25::kNose + 1]) - Vec2(j[3 * body25::kMidHip], j[3 * body25::kMidHip + 1]);
    return true;
  }
  // In shoulder widths of this frame: a bow toward the camera brings the
  // shoulders closer, so their width in pixels grows at the bottom of the bow.
  double width = 0;
  if (!head_over_shoulders(j, out, &width)) return false;
  out /= width;
  out.y() -= kTorsoBw;  // image y points down: the virtual hip is below the shoulders
  return true;
}

bool segment_joints_present(const double* j, unsigned parts, AngleConvention c) {
  auto has = [&](int i) { return joint_present(j + 3 * i, 0.0); };
  if ((parts & kRightArm) && !(has(body25::kRWrist) && has(body25::kRElbow) && has(body25::kRShoulder))) return false;
  if ((parts & kLeftArm) && !(has(body25::kLWrist) && has(body25::kLElbow) && has(body25::kLShoulder))) return false;
  Vec2 v;
  if ((parts & kTrunk) && !trunk_vector(j, c, v)) return false;
  return true;
}

double theta_deg(const Vec2& b, const Vec2& e, AngleConvention c) {
  if (!(b.norm() > 0) || !(e.norm() > 0)) return 0.0;
  const Vec2 nb = b.normalized(), ne = e.normalized();
  return published_round((elevation(ne, c == AngleConvention::Published) - elevation(nb, false)) * kDeg, c);
}

double phi_deg(const Vec2& b, const Vec2& e, AngleConvention c) {
  if (!(b.norm() > 0) || !(e.norm() > 0)) return 0.0;
  const Vec2 ne = e.normalized();
  const double a_end = std::atan2(std::abs(ne.y()), ne.x());
  double a_begin;
  if (c == AngleConvention::Published) {
    a_begin = std::atan2(std::abs(b.y()), b.y() / b.norm());
  } else {
    const Vec2 nb = b.normalized();
    a_begin = std::atan2(std::abs(nb.y()), nb.x());
  }
  return published_round((a_end - a_begin) * kDeg, c);
}

double lambda_deg(const Vec2& b, const Vec2& e, AngleConvention c) {
  if (!(b.norm() > 0) || !(e.norm() > 0)) return 0.0;
  if (c == AngleConvention::Published) {
    const double y1 = b.y() / b.norm(), y2 = e.y() / e.norm();
    double lam = 0.0;
    if (y2 >= y1) {
      if (y2 <= 0) lam = -std::acos(clamp1(y2 / y1));
      else if (!(y2 > y1)) lam = -(kPi - std::acos(clamp1(-y2 / y1)));
    } else {
      if (y2 <= 0) lam = std::acos(clamp1(y1 / y2));
      else if (!(y2 < y1)) lam = kPi - std::acos(clamp1(-y1 / y2));
    }
    return published_round(lam * kDeg, c);
  }
  // Vertical distances of the trunk top over the hip (negative = above the hip).
  const double yb = b.y(), ye = e.y();
  if (!(yb < 0)) return 0.0;  // the begin pose must be upright
  if (ye >= yb) {             // moving down (toward / past the hip)
    return (ye <= 0 ? std::acos(clamp1(ye / yb)) : kPi - std::acos(clamp1(ye / -yb))) * kDeg;
  }
  // rising: the end is the upright pose
  return -(yb <= 0 ? std::acos(clamp1(yb / ye)) : kPi - std::acos(clamp1(yb / -ye))) * kDeg;
}

void segment_angles(const double* jb, const double* je, unsigned parts, AngleConvention c, double out[5]) {
  std::fill(out, out + 5, 0.0);
  auto xy = [](const double* j, int i) { return Vec2(j[3 * i], j[3 * i + 1]); };
  auto ok = [&](std::initializer_list<int> idx) {
    for (int i : idx)
      if (!joint_present(jb + 3 * i, 0.0) || !joint_present(je + 3 * i, 0.0)) return false;
    return true;
  };
  const struct {
    unsigned part;
    int wrist, elbow, shoulder, theta, phi;
  } arms[2] = {{kRightArm, body25::kRWrist, body25::kRElbow, body25::kRShoulder, 0, 2},
               {kLeftArm, body25::kLWrist, body25::kLElbow, body25::kLShoulder, 1, 3}};
  for (const auto& a : arms) {
    if (!(parts & a.part)) continue;
    if (ok({a.wrist, a.shoulder}))
      out[a.theta] = theta_deg(xy(jb, a.wrist) - xy(jb, a.shoulder), xy(je, a.wrist) - xy(je, a.shoulder), c);
    if (ok({a.wrist, a.elbow}))
      out[a.phi] = phi_deg(xy(jb, a.wrist) - xy(jb, a.elbow), xy(je, a.wrist) - xy(je, a.elbow), c);
  }
  Vec2 tb, te;
  if ((parts & kTrunk) && trunk_vector(jb, c, tb) && trunk_vector(je, c, te)) out[4] = lambda_deg(tb, te, c);
}

}  // namespace hri_intent
