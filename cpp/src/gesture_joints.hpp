// Internal helpers shared by the gesture classifier, the landmark filter and
// the gesture stream: joint access on BODY_25 rows, the arms' joints, the
// raised-arm line.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hri_intent/common.hpp"
#include "hri_intent/posture.hpp"

namespace hri_intent::detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An arm counts as raised when its wrist is less than this far below its
// shoulder (shoulder widths; hanging arms are 0.7 widths below with the
// elbow, the wrist about 1.3).
constexpr double kRaisedBelowShoulderBw = 0.5;

inline bool present(const double* j, int i) { return joint_present(j + 3 * i, 0.0); }
inline Vec2 xy(const double* j, int i) { return Vec2(j[3 * i], j[3 * i + 1]); }

// The median of the finite values; NaN if there are none.
inline double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct ArmJoints {
  int wrist, elbow, shoulder;
};
constexpr ArmJoints kArms[2] = {{body25::kRWrist, body25::kRElbow, body25::kRShoulder},
                                {body25::kLWrist, body25::kLElbow, body25::kLShoulder}};

}  // namespace hri_intent::detail
