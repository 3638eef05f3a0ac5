#include "hri_intent/landmark_filter.hpp"

#include <algorithm>
#include <cmath>

#include "gesture_joints.hpp"

namespace hri_intent {

namespace {
using detail::kArms;
using detail::present;
using detail::xy;

// One Euro smoothing factor for a step of dt seconds at cutoff fc (Hz).
double euro_alpha(double dt, double fc) {
  const double tau = 1.0 / (2.0 * kPi * fc);
  return 1.0 / (1.0 + tau / dt);
}

// The hanging wrist out of view (impute_hanging_wrist), in shoulder widths:
// the upper arm points down when the elbow is this far below its shoulder
// (hanging: 0.7); a wrist last seen more than this above its elbow did not
// leave the view downwards; a joint seen this far below the elbow means the
// lower body is in view (the hips hang ~0.7 below the elbows).
constexpr double kUpperArmDownBw = 0.35;
constexpr double kWristOutAboveElbowBw = 0.25;
constexpr double kLowerBodyBelowElbowBw = 0.3;
constexpr double kForearmPerUpperArm = 0.96;  // forearm / upper arm length (0.68 / 0.71 shoulder widths)
constexpr double kImputedConfidence = 0.05;   // a guessed joint: present, but weak
constexpr double kJumpConfirmS = 0.1;  // a jump beyond the filter's limit is followed once this long confirmed (s)
}  // namespace

void LandmarkFilter::Bridge::apply(BodyFrame& f) const {
  if (!(f.t > t0 && f.t < t1)) return;
  const double w = (f.t - t0) / (t1 - t0);
  double* q = f.joints + 3 * joint;
  q[0] = from[0] + w * (to[0] - from[0]);
  q[1] = from[1] + w * (to[1] - from[1]);
  q[2] = std::min(from[2], to[2]);
}

void LandmarkFilter::reset() {
  for (auto& tr : tracks_) tr = JointTrack{};
  last_frame_t_ = 0;
  n_bridges_ = 0;
}

void LandmarkFilter::filter(const BodyFrame& raw, double scale, BodyFrame& out) {
  out.t = raw.t;
  out.measured = 0;
  n_bridges_ = 0;
  for (int j = 0; j < body25::kNumJoints; ++j) {
    JointTrack& tr = tracks_[j];
    const double* z = raw.joints + 3 * j;
    double* o = out.joints + 3 * j;
    // Missing unless accepted below; a joint of a live track not seen for at
    // most max_gap_s is held at its filtered position (bridged linearly once
    // it is seen again), so the gate does not read a dropped joint as a stop
    // or the head's reference switching from the nose to the eyes as a bow.
    const double dt = raw.t - tr.last_t;
    const bool hold = tr.live && dt <= cfg_.max_gap_s;
    o[0] = hold ? tr.ax[0].x : 0.0;
    o[1] = hold ? tr.ax[1].x : 0.0;
    o[2] = hold ? tr.c : 0.0;
    if (!present(raw.joints, j) || !(scale > 0)) continue;
    if (!tr.live || dt > cfg_.max_gap_s) {  // first sight, or after a long gap: start afresh
      tr = JointTrack{};
      tr.ax[0].x = z[0];
      tr.ax[1].x = z[1];
      tr.live = true;
      tr.last_t = raw.t;
      tr.c = z[2];
      o[0] = z[0], o[1] = z[1], o[2] = z[2];
      out.measured |= std::uint32_t{1} << j;
      continue;
    }
    const double limit = (cfg_.jump_bw + cfg_.jump_bw_per_s * dt) * scale;
    if (std::hypot(z[0] - tr.ax[0].x, z[1] - tr.ax[1].x) > limit) {
      // Accept the jump only once the measurements have stayed with it for
      // kJumpConfirmS (the next frame at 10 FPS; a glitch of MediaPipe's lasts
      // a frame or two at 30 FPS).
      const bool consistent = tr.held && std::hypot(z[0] - tr.held_xy[0], z[1] - tr.held_xy[1]) <= limit;
      if (!consistent) tr.held_t = raw.t;
      tr.held = true;
      tr.held_xy[0] = z[0], tr.held_xy[1] = z[1];
      if (raw.t - tr.held_t < kJumpConfirmS - 1e-6) continue;  // held in this frame; bridged if the joint goes on
      tr.ax[0] = Axis{z[0], 0.0};  // a real move: follow it at once
      tr.ax[1] = Axis{z[1], 0.0};
    }
    tr.held = false;
    // One Euro update, the speed in shoulder widths / s; confidence weighs it.
    const double weight = std::min(1.0, std::max(z[2], 0.0) / cfg_.filter_full_confidence);
    const double ad = euro_alpha(dt, cfg_.filter_d_cutoff_hz);
    double speed2 = 0;
    for (int k = 0; k < 2; ++k) {
      Axis& a = tr.ax[k];
      a.dx += ad * ((z[k] - a.x) / dt - a.dx);
      speed2 += a.dx * a.dx;
    }
    const double fc = cfg_.filter_min_cutoff_hz + cfg_.filter_beta * std::sqrt(speed2) / scale;
    const double alpha = weight * euro_alpha(dt, fc);
    const double before[2] = {tr.ax[0].x, tr.ax[1].x};
    for (int k = 0; k < 2; ++k) tr.ax[k].x += alpha * (z[k] - tr.ax[k].x);
    o[0] = tr.ax[0].x, o[1] = tr.ax[1].x, o[2] = z[2];
    out.measured |= std::uint32_t{1} << j;
    // Frames since the last accepted measurement had the joint missing: bridge them.
    if (tr.last_t < last_frame_t_) {
      Bridge& b = bridges_[n_bridges_++];
      b = Bridge{j, tr.last_t, raw.t, {before[0], before[1], z[2]}, {o[0], o[1], o[2]}};
    }
    tr.last_t = raw.t;
    tr.c = z[2];
  }
  for (int arm = 0; arm < 2; ++arm) impute_hanging_wrist(raw, arm, scale, out);
  last_frame_t_ = raw.t;
}

// A person about 1 m from the camera has the lower body and hanging hands
// below the image's bottom edge. A wrist not seen (beyond the gap bridging)
// whose upper arm points down, while nothing in the frame is seen lower than
// its elbow, and which went out of view downwards (last seen at most a little
// above its elbow) or was never seen, hangs out of view: it is put a forearm
// straight below the elbow (a hanging forearm is vertical). Without it the rest pose of a close
// person would have no wrist, and a raise (a prayer's hands coming to the
// chest, a hand held out) would be a wrist appearing from nowhere instead of
// a movement from rest.
void LandmarkFilter::impute_hanging_wrist(const BodyFrame& raw, int arm, double s, BodyFrame& out) const {
  const detail::ArmJoints& a = kArms[arm];
  double* w = out.joints + 3 * a.wrist;
  if (present(out.joints, a.wrist) || !present(out.joints, a.elbow) || !present(out.joints, a.shoulder) || !(s > 0))
    return;
  const Vec2 shoulder = xy(out.joints, a.shoulder), elbow = xy(out.joints, a.elbow);
  if (elbow.y() - shoulder.y() < kUpperArmDownBw * s) return;  // the upper arm does not point down
  const JointTrack& tr = tracks_[a.wrist];
  if (tr.live && tr.ax[1].x < elbow.y() - kWristOutAboveElbowBw * s) return;  // last seen well above the elbow
  for (int j = 0; j < body25::kNumJoints; ++j)
    if (present(raw.joints, j) && raw.joints[3 * j + 1] > elbow.y() + kLowerBodyBelowElbowBw * s) return;  // in view
  const Vec2 hand = elbow + Vec2(0.0, kForearmPerUpperArm * (elbow - shoulder).norm());  // image y points down
  w[0] = hand.x(), w[1] = hand.y(), w[2] = kImputedConfidence;
}

}  // namespace hri_intent
