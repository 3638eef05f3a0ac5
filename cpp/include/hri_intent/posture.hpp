// Posture (thesis Sec. 3.3.3): how square the shoulders are to the camera.
// Body joints: BODY_25 rows of (x_px, y_px, confidence); a missing joint is (0, 0, 0).
#pragma once

#include <cmath>

#include "hri_intent/common.hpp"

namespace hri_intent {

/// A joint is present when x, y, c are finite, (x, y) != (0, 0) and c >= min_confidence.
inline bool joint_present(const double* p, double min_confidence) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && !(p[0] == 0.0 && p[1] == 0.0) &&
         p[2] >= min_confidence;
}

/// Thesis feature (eq. 3.26): |x_RShoulder - x_LShoulder| in pixels; NaN when a shoulder is missing.
/// `joints` points at 25 * 3 doubles (row-major).
double shoulder_width_px(const double* joints, double min_confidence = 0.0);

/// A body seen from the back: the subject's right shoulder (joint 2) to the
/// image's right of the left one (joint 5; facing the camera it is on the
/// image's left), or the nose and both eyes missing while an ear is seen.
bool seen_from_back(const double* joints, double min_confidence = 0.0);

/// Distance- and image-size-independent variant: horizontal shoulder width
/// divided by the torso length |Neck - MidHip| (MidHip from the two hips when
/// missing; Neck from the mid-shoulders when missing), negative for a body
/// seen from the back (seen_from_back), so that a back scores as narrower than
/// any side view. Torso length does not shrink when the person turns about the
/// vertical axis, so the ratio keeps the thesis feature's meaning at any
/// distance. NaN when undefined.
double shoulder_width_ratio(const double* joints, double min_confidence = 0.0);

}  // namespace hri_intent
