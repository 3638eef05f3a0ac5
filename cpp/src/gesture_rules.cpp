// The kinematic rules on the HMM bank's decision (GestureClassifier): the
// hand-height rules and the gesture structure checks.
#include "hri_intent/gesture_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gesture_joints.hpp"

namespace hri_intent {

namespace {
using detail::kNaN;
using detail::kRaisedBelowShoulderBw;
using detail::median;
using detail::present;
using detail::xy;

// Gesture structure checks (default mode), in shoulder widths of each frame;
// measured on the thesis recordings and on the synthetic non-gesture scenes
// (hri_intent.evaluation.synth, seeds below 2000).
// A greeting's hand is not at the face: in most of its raised frames (of
// those with a face point seen) the wrist is at least this far from the
// nearest of nose, eyes and ears. Thesis waves and handshakes 0.51-1.0
// (medians over the raised frames); scratching the head, drinking, a phone
// <= 0.32.
constexpr double kHandAtFaceBw = 0.4;
// A handshake's hand is held out forward, so it is foreshortened: in most of
// its raised frames the wrist is within this distance of its shoulder in the
// image. Thesis handshakes <= 0.79 (synthetic 0.87; medians over the raised
// frames); an arm stretched sideways (pointing) 1.3, nearly the whole arm (1.39).
constexpr double kHandshakeReachBw = 1.05;
// Joined hands are not crossed: the right wrist (image left) further than
// this to the image's right of the left wrist is crossing the arms.
constexpr double kCrossedWristsBw = 0.25;
// A bow or a prayer faces the camera throughout: the shoulder width varies by
// at most this factor (max / min) over the gesture. A bow towards the camera
// widens the shoulders 1.3x (bow.csv, synthetic 1.46x); turning and walking
// towards the camera change them by 2-20x.
constexpr double kFacingWidthRatio = 1.8;
// A bow drops the head over shoulders that stay in place: the neck moves at
// most this far from where it started (bow.csv <= 0.51 up to the report, also with 3 px jitter
// or 10 % missing joints; synthetic bows 0.46), and is measured (not held
// over a gap) in at least kBowSeenFraction of the frames (sitting down and
// standing up move it by more than a shoulder width, or out of the image).
constexpr double kBowNeckTravelBw = 0.7;
constexpr double kBowSeenFraction = 0.75;
// A bow starts upright, so its neck never rises far above where it started
// (bow.csv <= 0.10 shoulder widths, 0.14 with 3 px jitter; synthetic bows
// 0.03); standing up from a chair leans forward, then the neck rises 0.5 and more.
constexpr double kBowNeckRiseBw = 0.3;
constexpr int kFace[5] = {body25::kNose, body25::kREye, body25::kLEye, body25::kREar, body25::kLEar};
}  // namespace

GestureKind gesture_kind(const std::string& name) {
  if (name == "handshake_right") return GestureKind::HandshakeRight;
  if (name == "handshake_left") return GestureKind::HandshakeLeft;
  if (name == "wave_right") return GestureKind::WaveRight;
  if (name == "wave_left") return GestureKind::WaveLeft;
  if (name == "bow") return GestureKind::Bow;
  if (name == "pray") return GestureKind::Pray;
  return GestureKind::Other;
}

namespace {
// The hand-height rules' upright forearm: the wrist this far above its elbow (shoulder widths), the
// elbow at least kUprightElbowBelowShoulderBw below its shoulder (the upper arm down), the hand at most
// kUprightHandBelowShoulderBw below the shoulder. Natural waves beside the head: 0.5-0.9 above the
// elbow; the thesis's handshakes lift the elbow to the shoulder, a handshake offered at the waist
// holds the wrist level with it.
constexpr double kUprightForearmBw = 0.45;
constexpr double kUprightElbowBelowShoulderBw = 0.25;
constexpr double kUprightHandBelowShoulderBw = 0.1;

struct SecondHighest {  // the second-highest of the values added (one outlier frame does not count)
  double top = -std::numeric_limits<double>::infinity(), second = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (v > top) second = top, top = v;
    else if (v > second) second = v;
  }
};
}  // namespace

void GestureClassifier::apply_high_hand_rules(GestureResult& r, const std::vector<BodyFrame>& f, int first,
                                              int last) const {
  r.hmm_model = r.model;
  if (r.model < 0 || !std::isfinite(cfg_.wave_hand_above_shoulder_bw)) return;
  for (const auto& h : rules_) {
    if (h.from != r.model && h.to != r.model) continue;
    const int wrist = h.arm == 0 ? body25::kRWrist : body25::kLWrist;
    const int shoulder = h.arm == 0 ? body25::kRShoulder : body25::kLShoulder;
    const int elbow = h.arm == 0 ? body25::kRElbow : body25::kLElbow;
    // the second-highest of the hand over its shoulder, and of the wrist over a low elbow (widths)
    SecondHighest hand, forearm;
    int seen = 0;
    for (int i = first; i <= last; ++i) {
      const double* j = f[i].joints;
      const double w = body_scale_px(j);
      if (!(w > 0) || !present(j, wrist) || !present(j, shoulder)) continue;
      ++seen;
      hand.add((j[3 * shoulder + 1] - j[3 * wrist + 1]) / w);  // image y points down
      if (present(j, elbow) && j[3 * elbow + 1] - j[3 * shoulder + 1] >= kUprightElbowBelowShoulderBw * w)
        forearm.add((j[3 * elbow + 1] - j[3 * wrist + 1]) / w);
    }
    const double second = hand.second;
    if (seen < 3) return;  // too little of the hand seen to overrule the bank
    if (second < -kRaisedBelowShoulderBw) {  // the hand never came up: an arm swinging, no greeting
      r.model = -1;
      return;
    }
    // A hand raised beside the head on an upright forearm (the elbow low, out of the way) is a wave
    // however low the hand: a handshake's forearm points forward, at the camera.
    const bool upright = forearm.second >= kUprightForearmBw && second >= -kUprightHandBelowShoulderBw;
    const bool high = second > cfg_.wave_hand_above_shoulder_bw || upright;
    if (r.model == h.from && high) r.model = h.to;
    else if (r.model == h.to && !high) r.model = h.from;
    return;
  }
}

void GestureClassifier::check_structure(GestureResult& r, const std::vector<BodyFrame>& f, int first, int last) const {
  if (r.model < 0 || kinds_.empty() || cfg_.thesis_compatible) return;
  const GestureKind kind = kinds_[r.model];
  if (kind == GestureKind::Other) return;
  auto reject = [&r] { r.model = -1; };
  if (kind != GestureKind::Bow && kind != GestureKind::Pray) {  // one arm's greeting
    const bool right = kind == GestureKind::HandshakeRight || kind == GestureKind::WaveRight;
    const int wrist = right ? body25::kRWrist : body25::kLWrist;
    const int shoulder = right ? body25::kRShoulder : body25::kLShoulder;
    // Counted over the raised frames (most of them decide), on squared distances.
    int raised = 0, faced = 0, at_face = 0, far_reach = 0;
    for (int i = first; i <= last; ++i) {
      const double* j = f[i].joints;
      if (!present(j, body25::kRShoulder) || !present(j, body25::kLShoulder) || !present(j, wrist)) continue;
      const double w2 = (xy(j, body25::kRShoulder) - xy(j, body25::kLShoulder)).squaredNorm();  // shoulder width^2
      const double below = j[3 * wrist + 1] - j[3 * shoulder + 1];  // image y points down
      if (!(w2 > 0) || (below > 0 && below * below > kRaisedBelowShoulderBw * kRaisedBelowShoulderBw * w2)) continue;
      ++raised;
      far_reach += (xy(j, wrist) - xy(j, shoulder)).squaredNorm() > kHandshakeReachBw * kHandshakeReachBw * w2;
      double nearest2 = std::numeric_limits<double>::infinity();
      for (int p : kFace)
        if (present(j, p)) nearest2 = std::min(nearest2, (xy(j, wrist) - xy(j, p)).squaredNorm());
      if (!std::isfinite(nearest2)) continue;  // no face seen in this frame
      ++faced;
      at_face += nearest2 < kHandAtFaceBw * kHandAtFaceBw * w2;
    }
    if (2 * at_face > faced) return reject();
    const bool handshake = kind == GestureKind::HandshakeRight || kind == GestureKind::HandshakeLeft;
    if (handshake && 2 * far_reach > raised) return reject();
    return;
  }
  double w_min = std::numeric_limits<double>::infinity(), w_max = 0.0;
  std::vector<double> widths;
  for (int i = first; i <= last; ++i) {
    const double* j = f[i].joints;
    const double w = body_scale_px(j);
    if (!(w > 0)) continue;
    widths.push_back(w);
    w_min = std::min(w_min, w);
    w_max = std::max(w_max, w);
    if (kind == GestureKind::Pray && present(j, body25::kRWrist) && present(j, body25::kLWrist) &&
        (j[3 * body25::kRWrist] - j[3 * body25::kLWrist]) / w > kCrossedWristsBw)
      return reject();
  }
  if (widths.empty() || w_max > kFacingWidthRatio * w_min) return reject();
  if (kind == GestureKind::Bow) {
    const double w = median(widths);
    int seen = 0;
    double neck0 = kNaN;
    for (int i = first; i <= last; ++i) {
      const double* j = f[i].joints;
      if (!present(j, body25::kNeck) || !present(j, body25::kRShoulder) || !present(j, body25::kLShoulder)) continue;
      seen += (f[i].measured >> body25::kNeck) & 1u;  // held over a gap: present, not seen
      const double y = j[3 * body25::kNeck + 1];
      if (std::isnan(neck0)) neck0 = y;
      if (std::abs(y - neck0) > kBowNeckTravelBw * w || neck0 - y > kBowNeckRiseBw * w) return reject();  // y down
    }
    if (seen < kBowSeenFraction * (last - first + 1)) return reject();
  }
}

}  // namespace hri_intent
