// The five segment angles of thesis Sec. 3.4.2 (eq. 3.31-3.43), degrees.
// Image frame: x right, y down, pixels (any unit: only directions and ratios matter).
#pragma once

#include "hri_intent/common.hpp"

namespace hri_intent {

/// Which formulas: `Published` reproduces the published code (the features of
/// gestures_detection/data.csv, quirks included); `Geometric` follows the
/// thesis's intent with the quirks removed. Where they differ:
/// * theta: both use the wrist's elevation seen from the shoulder,
///   atan(y / |x|) (the published slope with its sign fix; the text's
///   m = x / y cannot tell a raised arm from a lowered one). Published: at
///   x = 0 the end point takes the opposite sign of the begin point's rule.
/// * phi: the forearm direction folded into the lower half plane,
///   atan2(|y|, x), seen from the elbow. Published: the begin point's x is
///   overwritten by its normalised y and its y is left unnormalised.
/// * lambda: trunk bending by eq. 3.39-3.42 of the head over the hip. The
///   text names the neck; both conventions use the head, because a bow toward
///   a frontal camera barely shortens the neck-hip line in the image
///   (measured on bow.csv: 0.15 shoulder widths) while the nose drops by 0.5.
///   Published: the nose over the mid-hip (joint 8), both vectors normalised
///   (which leaves almost no signal). Geometric: the vertical distances the
///   text uses (down > 0, up < 0) of the head (nose; else the eyes' or the
///   ears' midpoint) over a virtual hip kTorsoBw shoulder widths below the
///   shoulders' midpoint, so only joints above the shoulders are needed (a
///   person at 1 m from the camera has the hips out of view).
enum class AngleConvention { Published, Geometric };

/// Shoulders-to-mid-hip height in shoulder widths (median over bow.csv: 1.42).
constexpr double kTorsoBw = 1.4;

/// The head (nose; else the eyes' or the ears' midpoint) minus the shoulders'
/// midpoint (px), and the shoulder width (px) if `width` is given; false when
/// those joints are missing.
bool head_over_shoulders(const double* joints, Vec2& out, double* width = nullptr);

/// The trunk vector lambda is measured on: published, the nose minus the
/// mid-hip (px); geometric, the head minus the virtual hip in the frame's
/// shoulder widths.
/// False when its joints are missing.
bool trunk_vector(const double* joints, AngleConvention c, Vec2& out);

/// theta (eq. 3.31-3.35) from the wrist-minus-shoulder vectors at the segment's begin and end.
double theta_deg(const Vec2& wrist_rel_shoulder_begin, const Vec2& wrist_rel_shoulder_end, AngleConvention c);
/// phi (eq. 3.36-3.38) from the wrist-minus-elbow vectors.
double phi_deg(const Vec2& wrist_rel_elbow_begin, const Vec2& wrist_rel_elbow_end, AngleConvention c);
/// lambda (eq. 3.39-3.42) from the trunk-top-minus-mid-hip vectors.
double lambda_deg(const Vec2& top_rel_hip_begin, const Vec2& top_rel_hip_end, AngleConvention c);

/// Body parts a segment involves.
enum SegmentPart : unsigned { kRightArm = 1, kLeftArm = 2, kTrunk = 4 };

/// [theta1, theta2, phi1, phi2, lambda] for a segment between two BODY_25
/// frames (25 x 3 each); angles of parts not involved are 0, and an angle
/// whose joints are missing at either end is 0 too.
/// (GestureClassifier picks begin and end frames where the joints are there.)
/// True when `joints` hold every joint the angles of `parts` need.
bool segment_joints_present(const double* joints, unsigned parts, AngleConvention c);

void segment_angles(const double* joints_begin, const double* joints_end, unsigned parts, AngleConvention c,
                    double out[5]);

}  // namespace hri_intent
