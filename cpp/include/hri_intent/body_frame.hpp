// One frame of one person's body, as the gesture detector takes it.
#pragma once

#include <cstdint>
#include <limits>

#include "hri_intent/common.hpp"
#include "hri_intent/posture.hpp"

namespace hri_intent {

/// One frame of one person: time (s) and 25 BODY_25 joints (x_px, y_px, c).
struct BodyFrame {
  double t;
  double joints[75];
  // Bit j set: joint j was measured in this frame. The stream clears it for a
  // joint it holds over a short gap, bridges or imputes (the joint present
  // all the same); frames given whole (classify) have every joint measured.
  std::uint32_t measured = ~std::uint32_t{0};
};

/// Shoulder width (px, Euclidean) of one frame; NaN if a shoulder is missing.
inline double body_scale_px(const double* joints) {
  const double* r = joints + 3 * body25::kRShoulder;
  const double* l = joints + 3 * body25::kLShoulder;
  if (!joint_present(r, 0.0) || !joint_present(l, 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (Vec2(r[0], r[1]) - Vec2(l[0], l[1])).norm();
}

}  // namespace hri_intent
