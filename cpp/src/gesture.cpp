#include "hri_intent/gesture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gesture_joints.hpp"

namespace hri_intent {

namespace {
using detail::kArms;
using detail::kNaN;
using detail::kRaisedBelowShoulderBw;
using detail::median;
using detail::present;
using detail::xy;

// The joints the gesture detector watches (thesis: 0..8).
constexpr int kWatched = 9;

// A part's reference vector per frame (px): an arm's wrist minus its
// shoulder; the trunk: the nose over the mid-hip (published) or the head over
// the shoulders (geometric; the virtual hip of lambda moves with the shoulder
// width, which grows as a bow comes toward the camera and would hide part of
// the bow). Missing -> held from the nearest valid frame.
std::vector<Vec2> track(const std::vector<BodyFrame>& f, unsigned part, AngleConvention c) {
  const size_t n = f.size();
  std::vector<Vec2> out(n, Vec2(kNaN, kNaN));
  const int a = part == kRightArm ? body25::kRWrist : body25::kLWrist;
  const int b = part == kRightArm ? body25::kRShoulder : body25::kLShoulder;
  for (size_t i = 0; i < n; ++i) {
    Vec2 v;
    if (part == kTrunk) {
      if (c == AngleConvention::Published ? trunk_vector(f[i].joints, c, v) : head_over_shoulders(f[i].joints, v)) out[i] = v;
    } else if (present(f[i].joints, a) && present(f[i].joints, b)) {
      out[i] = xy(f[i].joints, a) - xy(f[i].joints, b);
    }
  }
  for (size_t i = 1; i < n; ++i)
    if (!out[i].allFinite()) out[i] = out[i - 1];
  for (size_t i = n - 1; i-- > 0;)
    if (!out[i].allFinite()) out[i] = out[i + 1];
  return out;
}

struct PartSpec {
  unsigned part;
  bool vertical;   // only the y component moves the part (trunk)
};

// A two-arm segment (both arms moving together) is labelled by rule: the
// segment tables hold almost none. Both wrists rising (seen from their
// shoulders) by more than this is hands to the chest (Table 5.1's 8: a hanging
// wrist points 90 deg down, hands joined at the chest about 55 deg), anything
// else is lowering (0).
constexpr double kHandsToChestDeg = -20.0;

// Gesture structure checks (default mode), in shoulder widths of each frame;
// measured on the thesis recordings and on the synthetic non-gesture scenes
// (hri_intent.synth, seeds below 2000).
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
// The classifier's label of a one-arm segment, kept only if that arm can
// make it (Table 5.1: 0 lower, 1 / 2 raise, 4 / 5 and 6 / 7 the right / left
// forearm's swings): an arm segment whose angles are nearly zero (a wrist
// carried along by a turn, a step, a bow) lies nearest the trunk segments in
// angle space, and "trunk down" from an arm would read as a bow. Any other
// label is of unknown kind (skipped by the HMMs).
// A one-arm segment whose wrist turned less than kCarriedAlongDeg both up or
// down (theta) and sideways (phi) is no arm movement of Table 5.1 (the
// annotation's smallest angles: a swing turns >= 15 deg, a raise >= 30): the
// arm was carried along by the trunk (a bow) or moved by the pose
// estimator's noise. Of unknown kind, not the classifier's nearest label.
constexpr double kCarriedAlongDeg = 15.0;
bool arm_carried_along(unsigned part, const double* angles) {
  if (part != kRightArm && part != kLeftArm) return false;
  const double theta = part == kRightArm ? angles[0] : angles[1], phi = part == kRightArm ? angles[2] : angles[3];
  return std::abs(theta) < kCarriedAlongDeg && std::abs(phi) < kCarriedAlongDeg;
}

int label_of_part(unsigned part, int label) {
  switch (part) {
    case kRightArm: return label == 0 || label == 1 || label == 4 || label == 5 ? label : kUnknownSegment;
    case kLeftArm: return label == 0 || label == 2 || label == 6 || label == 7 ? label : kUnknownSegment;
    default: return label;
  }
}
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

GestureClassifier::GestureClassifier(Classifier seg, std::vector<DiscreteHmm> models, int none, int end_symbol,
                                     GestureConfig cfg, std::vector<HighHandRule> rules,
                                     const std::vector<std::string>& names, bool collapse_repeats)
    : seg_(std::move(seg)), bank_(models), none_(none), end_symbol_(end_symbol), cfg_(cfg),
      rules_(std::move(rules)), collapse_(collapse_repeats) {
  if (!names.empty() && static_cast<int>(names.size()) != bank_.n_models())
    throw InvalidArgument("model_names: one name per model");
  for (const auto& n : names) kinds_.push_back(gesture_kind(n));
  // bank_ has checked the HMMs: at least one, all over the same symbols
  if (classifier_n_features(seg_) != 5) throw InvalidArgument("segment classifier must take the 5 segment angles");
  if (none_ < -1 || none_ >= bank_.n_models()) throw InvalidArgument("no-gesture model index out of range");
  const int symbols = bank_.n_symbols();
  for (int c : classifier_classes(seg_))
    if (c < 0 || c >= symbols) throw InvalidArgument("segment label " + std::to_string(c) + " is not an HMM symbol");
  if (end_symbol_ >= symbols) throw InvalidArgument("end symbol is not an HMM symbol");
  if (!(cfg_.still_end_s > 0) || !(cfg_.max_gesture_s > cfg_.still_end_s) || cfg_.max_frames < 8)
    throw InvalidArgument("gesture config: need still_end_s > 0, max_gesture_s > still_end_s, max_frames >= 8");
  if (!(cfg_.window_s >= 0) || cfg_.window_frames < 1) throw InvalidArgument("gesture config: bad smoothing window");
  if (!(cfg_.filter_min_cutoff_hz > 0) || !(cfg_.filter_beta >= 0) || !(cfg_.filter_d_cutoff_hz > 0) ||
      !(cfg_.filter_full_confidence > 0) || !(cfg_.jump_bw >= 0) || !(cfg_.jump_bw_per_s >= 0) || !(cfg_.max_gap_s >= 0) ||
      !(cfg_.speed_span_s > 0) || !(cfg_.gate_close_fraction > 0 && cfg_.gate_close_fraction <= 1) ||
      !(cfg_.min_move_bw >= 0) || !(cfg_.hold_s >= 0) || cfg_.wave_swings < 1)
    throw InvalidArgument("gesture config: filter cutoffs, confidence, span > 0; jump, gap, move, hold >= 0; "
                          "0 < gate_close_fraction <= 1; wave_swings >= 1");
  for (const auto& h : rules_)
    if (h.from < 0 || h.from >= n_models() || h.to < 0 || h.to >= n_models() || h.arm < 0 || h.arm > 1)
      throw InvalidArgument("high-hand rule: model index or arm out of range");
}

void GestureClassifier::apply_high_hand_rules(GestureResult& r, const std::vector<BodyFrame>& f, int first,
                                              int last) const {
  r.hmm_model = r.model;
  if (r.model < 0 || !std::isfinite(cfg_.wave_hand_above_shoulder_bw)) return;
  for (const auto& h : rules_) {
    if (h.from != r.model && h.to != r.model) continue;
    const int wrist = h.arm == 0 ? body25::kRWrist : body25::kLWrist;
    const int shoulder = h.arm == 0 ? body25::kRShoulder : body25::kLShoulder;
    double top = -std::numeric_limits<double>::infinity(), second = top;  // the two highest hands (widths)
    int seen = 0;
    for (int i = first; i <= last; ++i) {
      const double w = body_scale_px(f[i].joints);
      if (!(w > 0) || !present(f[i].joints, wrist) || !present(f[i].joints, shoulder)) continue;
      ++seen;
      const double above = (f[i].joints[3 * shoulder + 1] - f[i].joints[3 * wrist + 1]) / w;  // image y points down
      if (above > top) {
        second = top;
        top = above;
      } else if (above > second) {
        second = above;
      }
    }
    if (seen < 3) return;  // too little of the hand seen to overrule the bank
    if (second < -kRaisedBelowShoulderBw) {  // the hand never came up: an arm swinging, no greeting
      r.model = -1;
      return;
    }
    const bool high = second > cfg_.wave_hand_above_shoulder_bw;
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

std::vector<GestureSegment> GestureClassifier::segment(const std::vector<BodyFrame>& f, bool complete_only) const {
  std::vector<GestureSegment> segs;
  const size_t n = f.size();
  if (n < 3) return segs;
  std::vector<double> widths(n);
  for (size_t i = 0; i < n; ++i) widths[i] = body_scale_px(f[i].joints);
  const double scale = median(widths);
  if (!(scale > 0)) return segs;
  std::vector<double> dts(n - 1);
  for (size_t i = 1; i < n; ++i) dts[i - 1] = cfg_.thesis_compatible ? cfg_.thesis_dt_s : f[i].t - f[i - 1].t;
  const double dt_med = median(dts);
  if (!(dt_med > 0)) return segs;
  int win = cfg_.thesis_compatible ? cfg_.window_frames : static_cast<int>(std::lround(cfg_.window_s / dt_med));

  const PartSpec parts[3] = {{kRightArm, false}, {kLeftArm, false}, {kTrunk, true}};  // trunk: see segment_angles.hpp
  std::vector<GestureSegment> per_part;
  const int last_complete = complete_only ? static_cast<int>(n) - 1 - win / 2 : static_cast<int>(n) - 1;
  for (const PartSpec& ps : parts) {
    const std::vector<Vec2> rel = track(f, ps.part, cfg_.angles);
    if (!rel[0].allFinite()) continue;
    std::vector<double> motion(n, 0.0);
    for (size_t i = 1; i < n; ++i) {
      Vec2 d = rel[i] - rel[i - 1];
      if (ps.vertical) d.x() = 0;
      const double dt = dts[i - 1] > 0 ? dts[i - 1] : dt_med;
      if (cfg_.thesis_compatible) {
        const double gate = ps.vertical ? cfg_.trunk_gate_px : cfg_.gate_px;
        motion[i] = d.norm() > gate ? d.norm() / dt / dt : 0.0;  // thesis: dx / dt / dt
      } else {
        const double speed = d.norm() / scale / dt;  // shoulder widths per second
        const double gate = ps.vertical ? cfg_.trunk_gate_bw_per_s : cfg_.gate_bw_per_s;
        motion[i] = speed > gate ? speed : 0.0;
      }
    }
    const std::vector<double> smooth = smooth_centered(motion, win, cfg_.window);
    for (const auto& be : segments_from_extrema(smooth, !cfg_.thesis_compatible)) {
      if (be.second > last_complete) continue;
      Vec2 disp = rel[be.second] - rel[be.first];
      if (ps.vertical) disp.x() = 0;
      if (disp.norm() / scale < cfg_.min_segment_bw) continue;
      GestureSegment g{be.first, be.second, ps.part, {0, 0, 0, 0, 0}, 0};
      per_part.push_back(g);
    }
  }
  std::sort(per_part.begin(), per_part.end(), [](const GestureSegment& a, const GestureSegment& b) {
    return a.begin < b.begin || (a.begin == b.begin && a.parts < b.parts);
  });
  // Both arms moving together (hands to the chest) make one two-arm segment.
  std::vector<bool> used(per_part.size(), false);
  for (size_t i = 0; i < per_part.size(); ++i) {
    if (used[i]) continue;
    GestureSegment s = per_part[i];
    if (s.parts & (kRightArm | kLeftArm)) {
      for (size_t j = i + 1; j < per_part.size() && per_part[j].begin < s.end; ++j) {
        const GestureSegment& o = per_part[j];
        if (used[j] || !(o.parts & (kRightArm | kLeftArm)) || (o.parts & s.parts)) continue;
        const int overlap = std::min(s.end, o.end) - std::max(s.begin, o.begin);
        const int shorter = std::min(s.end - s.begin, o.end - o.begin);
        if (shorter > 0 && 2 * overlap > shorter) {
          s.parts |= o.parts;
          s.begin = std::min(s.begin, o.begin);
          s.end = std::max(s.end, o.end);
          used[j] = true;
          break;
        }
      }
    }
    used[i] = true;
    if (cfg_.thesis_compatible) {
      segment_angles(f[s.begin].joints, f[s.end].joints, s.parts, cfg_.angles, s.angles);
      bool all_zero = true;
      for (double a : s.angles) all_zero = all_zero && a == 0.0;
      s.label = all_zero ? 0 : classifier_predict(seg_, s.angles);  // thesis: an all-zero row is label 0
      segs.push_back(s);
      continue;
    }
    // Angles between the first and the last frame with the part's joints;
    // fewer than half the segment's span between them: a segment of unknown kind.
    int b = s.begin, e = s.end;
    while (b <= e && !segment_joints_present(f[b].joints, s.parts, cfg_.angles)) ++b;
    while (e >= b && !segment_joints_present(f[e].joints, s.parts, cfg_.angles)) --e;
    if (e <= b || 2 * (e - b) < s.end - s.begin) {
      std::fill(s.angles, s.angles + 5, 0.0);
      s.label = kUnknownSegment;
    } else {
      segment_angles(f[b].joints, f[e].joints, s.parts, cfg_.angles, s.angles);
      if (s.parts == (kRightArm | kLeftArm))
        s.label = s.angles[0] < kHandsToChestDeg && s.angles[1] < kHandsToChestDeg ? 8 : 0;
      else if (arm_carried_along(s.parts, s.angles))
        s.label = kUnknownSegment;
      else
        s.label = label_of_part(s.parts, classifier_predict(seg_, s.angles));
    }
    segs.push_back(s);
  }
  return segs;
}

GestureResult GestureClassifier::classify_labels(const std::vector<int>& labels) const {
  GestureResult r;
  if (labels.empty()) return r;
  std::vector<int> obs;
  obs.reserve(labels.size() + 1);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == kUnknownSegment) continue;
    // Models trained on collapsed sequences: immediate repeats are one movement.
    if (collapse_ && !obs.empty() && labels[i] == obs.back()) continue;
    obs.push_back(labels[i]);
  }
  if (obs.empty()) return r;
  if (end_symbol_ >= 0) obs.push_back(end_symbol_);
  r.log_likelihoods.resize(bank_.n_models());
  bank_.log_likelihoods(obs.data(), static_cast<int>(obs.size()), r.log_likelihoods.data());
  int best = -1, second = -1;
  for (int m = 0; m < n_models(); ++m) {
    if (best < 0 || r.log_likelihoods[m] > r.log_likelihoods[best]) {
      second = best;
      best = m;
    } else if (second < 0 || r.log_likelihoods[m] > r.log_likelihoods[second]) {
      second = m;
    }
  }
  const double lb = r.log_likelihoods[best];
  r.margin = second >= 0 ? lb - r.log_likelihoods[second] : std::numeric_limits<double>::infinity();
  const bool plausible = std::isfinite(lb) && lb / static_cast<double>(obs.size()) >= cfg_.min_loglik_per_symbol;
  r.model = (best == none_ || !plausible || r.margin < cfg_.reject_margin) ? -1 : best;
  return r;
}

GestureResult GestureClassifier::classify(const std::vector<BodyFrame>& frames) const {
  return decide(segment(frames), frames);
}

GestureResult GestureClassifier::classify_so_far(const std::vector<BodyFrame>& frames) const {
  return decide(segment(frames, true), frames);
}

GestureResult GestureClassifier::decide(std::vector<GestureSegment> segs, const std::vector<BodyFrame>& frames) const {
  std::vector<int> labels;
  labels.reserve(segs.size());
  for (const auto& s : segs) labels.push_back(s.label);
  GestureResult r = classify_labels(labels);
  r.segments = std::move(segs);
  if (!frames.empty()) {
    apply_kinematic_rules(r, frames, 0, static_cast<int>(frames.size()) - 1);
    r.start_s = frames.front().t;
    r.end_s = frames.back().t;
  }
  return r;
}

std::vector<GestureResult> GestureClassifier::classify_all(const std::vector<BodyFrame>& frames) const {
  std::vector<GestureResult> out;
  const std::vector<GestureSegment> segs = segment(frames);
  // Collapse immediate repeats first (as classify_labels does), keeping the segments.
  std::vector<int> labels;
  std::vector<std::pair<int, int>> span;  // segment index range per collapsed label
  for (int k = 0; k < static_cast<int>(segs.size()); ++k) {
    if (segs[k].label == kUnknownSegment) {  // not a symbol: joins the span of the label before it
      if (!span.empty()) span.back().second = k;
      continue;
    }
    if (collapse_ && !labels.empty() && labels.back() == segs[k].label) {
      span.back().second = k;
      continue;
    }
    labels.push_back(segs[k].label);
    span.emplace_back(k, k);
  }
  const int n = static_cast<int>(labels.size());
  if (n == 0) return out;
  if (!std::isfinite(cfg_.split_penalty) || n > 64) {  // one gesture per movement (the DP is O(n^2))
    GestureResult r = classify_labels(labels);
    apply_kinematic_rules(r, frames, 0, static_cast<int>(frames.size()) - 1);
    if (r.model >= 0) {
      r.segments = segs;
      r.start_s = frames.front().t;
      r.end_s = frames.back().t;
      out.push_back(std::move(r));
    }
    return out;
  }
  // best[i]: best score of labels[0, i) cut into chunks; a chunk scores its best model.
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  std::vector<double> best(n + 1, kNegInf);
  std::vector<int> cut(n + 1, 0);
  best[0] = 0;
  for (int i = 1; i <= n; ++i) {
    for (int j = 0; j < i; ++j) {
      if (best[j] == kNegInf) continue;
      const GestureResult r = classify_labels(std::vector<int>(labels.begin() + j, labels.begin() + i));
      double top = kNegInf;
      for (double v : r.log_likelihoods) top = std::max(top, v);
      const double v = best[j] + top - (j > 0 ? cfg_.split_penalty : 0.0);
      if (v > best[i]) {
        best[i] = v;
        cut[i] = j;
      }
    }
  }
  std::vector<std::pair<int, int>> chunks;
  for (int i = n; i > 0; i = cut[i]) chunks.emplace_back(cut[i], i);
  if (best[n] == kNegInf) chunks.assign(1, {0, n});
  std::reverse(chunks.begin(), chunks.end());
  for (const auto& c : chunks) {
    GestureResult r = classify_labels(std::vector<int>(labels.begin() + c.first, labels.begin() + c.second));
    if (r.model < 0) continue;
    const int s0 = span[c.first].first, s1 = span[c.second - 1].second;
    apply_kinematic_rules(r, frames, segs[s0].begin, segs[s1].end);
    if (r.model < 0) continue;
    r.segments.assign(segs.begin() + s0, segs.begin() + s1 + 1);
    r.start_s = frames[segs[s0].begin].t;
    r.end_s = frames[segs[s1].end].t;
    out.push_back(std::move(r));
  }
  return out;
}

// ---------------------------------------------------------------- streaming

namespace {
constexpr int kHeadChannel = 4;
// The gate's noise floor: this many times a channel's RMS speed while nothing
// moves (white noise rarely exceeds 3 RMS), learnt over about kNoiseTauS.
constexpr double kNoiseFloorRms = 3.0;
constexpr double kNoiseTauS = 3.0;

const GestureClassifier* required(const GestureClassifier* c) {
  if (c == nullptr) throw InvalidArgument("GestureStream needs a classifier");
  return c;
}
}  // namespace

GestureStream::GestureStream(const GestureClassifier* c) : clf_(required(c)), filter_(clf_->config()) {
  buf_.reserve(c->config().max_frames);
  ring_.resize(kRing);
}

void GestureStream::reset() {
  buf_.clear();
  has_prev_ = recording_ = confirmed_ = reported_ = continues_ = was_bent_ = false;
  was_raised_[0] = was_raised_[1] = seen_raised_[0] = seen_raised_[1] = false;
  ring_n_ = 0;
  filter_.reset();
  for (int c = 0; c < kChannels; ++c) noise_ms_[c] = 0, noise_seen_[c] = false;
  noise_t_ = 0;
  held_since_[0] = held_since_[1] = still_since_ = -1;
}

const BodyFrame& GestureStream::ring_at(int back) const { return ring_[(ring_head_ - back + kRing) % kRing]; }

int GestureStream::ring_reference(double t, double span) const {
  int k = 1;
  while (k < ring_n_ - 1 && t - ring_at(k).t < span) ++k;
  return std::min(k, ring_n_ - 1);
}

// A gap the filter closed, in the kept frames (those after its start).
void GestureStream::bridge(const LandmarkFilter::Bridge& b) {
  for (int k = 0; k < ring_n_; ++k) {
    BodyFrame& f = ring_[(ring_head_ - k + kRing) % kRing];
    if (f.t <= b.t0) break;
    b.apply(f);
  }
  for (size_t k = buf_.size(); k-- > 0;) {
    if (buf_[k].t <= b.t0) break;
    b.apply(buf_[k]);
  }
}

bool GestureStream::channel(const BodyFrame& f, int ch, Vec2& out) const {
  if (ch == kHeadChannel) {
    Vec2 v;
    if (!head_over_shoulders(f.joints, v)) return false;
    out = Vec2(0, v.y());  // the head's height over the shoulders: turning the head is no bow
    return true;
    return true;
  }
  const detail::ArmJoints& a = kArms[ch / 2];
  const int j = ch % 2 == 0 ? a.wrist : a.elbow;
  if (!present(f.joints, j) || !present(f.joints, a.shoulder)) return false;
  out = xy(f.joints, j) - xy(f.joints, a.shoulder);
  return true;
}

void GestureStream::speeds(double out[kChannels]) const {
  std::fill(out, out + kChannels, kNaN);
  if (ring_n_ < 2 || !(scale_px_ > 0)) return;
  const BodyFrame& now = ring_at(0);
  const BodyFrame& ref = ring_at(ring_reference(now.t, clf_->config().speed_span_s));
  const double dt = now.t - ref.t;
  // Not yet a full span of history (the first frames of a person): no speed;
  // over a shorter span the noise of the pose estimator would read as motion.
  if (dt < clf_->config().speed_span_s - 1e-9 && ring_n_ < kRing) return;
  for (int c = 0; c < kChannels; ++c) {
    Vec2 a, b;
    if (channel(now, c, a) && channel(ref, c, b)) out[c] = (a - b).norm() / scale_px_ / dt;
  }
}

bool GestureStream::displaced(const BodyFrame& f) const {
  for (int c = 0; c < kChannels; ++c) {
    Vec2 a, b;
    if (channel(f, c, a) && channel(start_, c, b) && (a - b).norm() > clf_->config().min_move_bw * scale_px_) return true;
  }
  return false;
}

// The head is still lower over the shoulders than when the movement began,
// by half of min_move_bw (a bow not yet back up).
bool GestureStream::bent(const BodyFrame& f) const {
  Vec2 now, then;
  return channel(f, kHeadChannel, now) && channel(start_, kHeadChannel, then) &&
         now.y() - then.y() > 0.5 * clf_->config().min_move_bw * scale_px_;  // image y points down
}

bool GestureStream::arm_raised(const BodyFrame& f, int arm) const {
  if (!(scale_px_ > 0)) return false;
  const detail::ArmJoints& a = kArms[arm];
  return present(f.joints, a.wrist) && present(f.joints, a.shoulder) &&
         f.joints[3 * a.wrist + 1] - f.joints[3 * a.shoulder + 1] < kRaisedBelowShoulderBw * scale_px_;
}

// Every part that left its rest in this movement is back there: each arm
// raised since was last seen down (a wrist lost while raised is not taken
// for a hand at rest; one lost below the raised line, e.g. out of the image's
// bottom as a person close to the camera lowers it, is), a trunk bent since
// is seen upright.
bool GestureStream::back_at_rest(const BodyFrame& f) const {
  if (!was_raised_[0] && !was_raised_[1] && !was_bent_) return false;
  for (int arm = 0; arm < 2; ++arm)
    if (was_raised_[arm] && seen_raised_[arm]) return false;
  Vec2 head;
  return !was_bent_ || (channel(f, kHeadChannel, head) && !bent(f));
}

bool GestureStream::finish(std::vector<GestureResult>& out) {
  out.clear();
  const bool lowering = clf_->config().ignore_lowering && started_raised_ && !buf_.empty() && !arm_raised(buf_.back());
  const bool counts = clf_->config().thesis_compatible || (confirmed_ && !reported_);
  if (buf_.size() >= 3 && !lowering && counts) {
    out = clf_->classify_all(buf_);
    for (auto& r : out) r.end_s = std::min(r.end_s, last_move_t_);
  }
  // A reported gesture that paused with the hand still up goes on in the next movement.
  continues_ = (reported_ || !out.empty()) && !buf_.empty() && arm_raised(buf_.back());
  buf_.clear();
  recording_ = confirmed_ = reported_ = false;
  return !out.empty();
}

// A gesture recognisable before its movement ends: a wave with its swings, a
// handshake with its hand held out, anything else with its pose held.
bool GestureStream::try_early(std::vector<GestureResult>& out) {
  const GestureConfig& cfg = clf_->config();
  const auto& rules = clf_->high_hand_rules();
  if (!reports_early() || buf_.size() < 3) return false;
  GestureResult r = clf_->classify_so_far(buf_);
  if (r.model < 0) return false;
  for (const auto& h : rules) {
    bool ready = false;
    if (r.model == h.to) {  // the arm's wave: count its forearm swings (Table 5.1: 4, 5 right; 6, 7 left)
      const int lo = h.arm == 0 ? 4 : 6;
      int swings = 0;
      for (const auto& s : r.segments) swings += s.label == lo || s.label == lo + 1;
      ready = swings >= cfg.wave_swings;
    } else if (r.model == h.from) {  // the arm's handshake: the hand held out
      ready = held_since_[h.arm] >= 0 && cur_.t - held_since_[h.arm] >= cfg.hold_s;
    }
    if (!ready) continue;
    return report_early(std::move(r), out);
  }
  // Any gesture once the body is back at rest (hands down, trunk upright)
  // after leaving it: a raised hand without swings lowered, a bow come back
  // up; deciding now rather than still_end_s later (not a lowering that began
  // raised: ignore_lowering's case).
  if (!started_raised_ && back_at_rest(cur_)) return report_early(std::move(r), out);
  // Any other gesture (a bow, a prayer) once its pose has been held still.
  for (const auto& h : rules)
    if (r.model == h.from || r.model == h.to) return false;
  if (still_since_ >= 0 && cur_.t - still_since_ >= cfg.hold_s) return report_early(std::move(r), out);
  return false;
}

// Splitting a movement into several gestures needs all of it: no early reports then.
bool GestureStream::reports_early() const {
  return !clf_->high_hand_rules().empty() && !std::isfinite(clf_->config().split_penalty);
}

bool GestureStream::report_early(GestureResult r, std::vector<GestureResult>& out) {
  r.start_s = buf_.front().t;
  r.end_s = cur_.t;
  out.clear();
  out.push_back(std::move(r));
  reported_ = true;
  return true;
}

bool GestureStream::feed(const BodyFrame& fr, std::vector<GestureResult>& out) {
  const GestureConfig& cfg = clf_->config();
  if (!std::isfinite(fr.t) || (has_prev_ && !(fr.t > prev_t_))) {
    ++skipped_;
    return false;
  }
  const double w = body_scale_px(fr.joints);
  if (w > 0) scale_px_ = scale_px_ > 0 ? 0.9 * scale_px_ + 0.1 * w : w;  // slow: a body length, not a pose
  if (cfg.thesis_compatible) return feed_thesis(fr, out);

  filter_.filter(fr, scale_px_, cur_);
  for (int i = 0; i < filter_.n_bridges(); ++i) bridge(filter_.bridge(i));
  ring_head_ = (ring_head_ + 1) % kRing;
  ring_[ring_head_] = cur_;
  ring_n_ = std::min(ring_n_ + 1, kRing);
  prev_t_ = fr.t;
  has_prev_ = true;

  double v[kChannels];
  speeds(v);
  // The noise estimate: the mean square speed of each channel outside
  // movements (clipped at the configured gate, so a gesture's onset adds
  // little), over about kNoiseTauS; a channel's first speed starts it, so a
  // noisy start opens no movement before the noise is known.
  auto base_gate = [&](int c) { return c == kHeadChannel ? cfg.trunk_gate_bw_per_s : cfg.gate_bw_per_s; };
  if (!recording_) {
    const double a = std::min(1.0, std::max(0.0, (cur_.t - noise_t_) / kNoiseTauS));
    for (int c = 0; c < kChannels; ++c) {
      if (!std::isfinite(v[c])) continue;
      const double x = std::min(v[c], base_gate(c));
      noise_ms_[c] = noise_seen_[c] ? noise_ms_[c] + a * (x * x - noise_ms_[c]) : x * x;
      noise_seen_[c] = true;
    }
  }
  noise_t_ = cur_.t;
  // The pose estimator's noise sets a floor under the opening level: a
  // multiple of the channel's RMS speed outside movements (not under the
  // closing level: a movement under way is not cut short by it).
  auto noise_floor = [&](int c) { return kNoiseFloorRms * std::sqrt(noise_ms_[c]); };
  bool open = false, moving = false;
  for (int c = 0; c < kChannels; ++c) {
    if (!std::isfinite(v[c])) continue;
    open = open || v[c] > std::max(base_gate(c), noise_floor(c));
    moving = moving || v[c] > cfg.gate_close_fraction * base_gate(c);
  }
  // A slow bow: the head's height over kSlowSpan, against the closing level
  // (and the noise floor, scaled to the longer span: the same noise
  // displacement over kSlowSpanS is a lower speed).
  const int slow_ref = ring_reference(cur_.t, kSlowSpanS);
  Vec2 h_now, h_then;
  const double slow_level = std::max(cfg.gate_close_fraction * base_gate(kHeadChannel),
                                     noise_floor(kHeadChannel) * cfg.speed_span_s / kSlowSpanS);
  const bool slow = !open && ring_n_ > 1 && cur_.t - ring_at(slow_ref).t >= kSlowSpanS - 1e-9 &&
                    channel(cur_, kHeadChannel, h_now) && channel(ring_at(slow_ref), kHeadChannel, h_then) &&
                    (h_now - h_then).norm() / scale_px_ / (cur_.t - ring_at(slow_ref).t) > slow_level;
  open = open || slow;
  if (moving) still_since_ = -1;
  else if (still_since_ < 0) still_since_ = cur_.t;
  for (int arm = 0; arm < 2; ++arm) {  // hands held raised and still
    const double s = v[2 * arm];
    const bool held = arm_raised(cur_, arm) && std::isfinite(s) && s <= cfg.gate_close_fraction * cfg.gate_bw_per_s;
    if (!held) held_since_[arm] = -1;
    else if (held_since_[arm] < 0) held_since_[arm] = cur_.t;
  }

  bool found = false;
  out.clear();
  if (!recording_) {
    continues_ = continues_ && arm_raised(cur_);  // the hands came down: the gesture is over
    if (!open) return false;
    // The movement began at the frame its speed was measured from.
    recording_ = true;
    confirmed_ = false;
    buf_.clear();
    const int first = slow ? slow_ref : ring_reference(cur_.t, cfg.speed_span_s);
    for (int k = first; k >= 0; --k) buf_.push_back(ring_at(k));
    start_ = buf_.front();
    started_raised_ = arm_raised(start_);
    was_raised_[0] = was_raised_[1] = was_bent_ = false;
    reported_ = continues_ && started_raised_;
    last_move_t_ = cur_.t;
  } else {
    buf_.push_back(cur_);
    if (moving) last_move_t_ = cur_.t;
  }
  peak_ = std::max(peak_, static_cast<int>(buf_.size()));
  confirmed_ = confirmed_ || displaced(cur_);
  // A pause with an arm raised or the trunk bent (the hold of a bow) is part of the gesture.
  const bool away = arm_raised(cur_) || bent(cur_);
  for (int arm = 0; arm < 2; ++arm) {
    if (present(cur_.joints, kArms[arm].wrist) && present(cur_.joints, kArms[arm].shoulder))
      seen_raised_[arm] = arm_raised(cur_, arm);
    was_raised_[arm] = was_raised_[arm] || arm_raised(cur_, arm);
  }
  was_bent_ = was_bent_ || bent(cur_);
  if (confirmed_ && !reported_) found = try_early(out);
  const double still_needed = away ? std::max(cfg.still_end_s, cfg.still_end_raised_s) : cfg.still_end_s;
  const bool still = cur_.t - last_move_t_ >= still_needed;
  const bool too_long = cur_.t - buf_.front().t >= cfg.max_gesture_s || static_cast<int>(buf_.size()) >= cfg.max_frames;
  if (still) {
    if (!found) found = finish(out);
    else finish(scratch_);
  } else if (too_long && !reported_ && !reports_early()) {
    if (!found) found = finish(out);  // no early reports (a split movement): the cut is decided
  } else if (too_long) {
    // A movement that never rests is followed on from here, without a decision
    // at the cut: a reported gesture going on is not reported again until it
    // rests, and endless motion (walking, fidgeting) makes no event by itself;
    // a gesture within it is still reported early.
    buf_.clear();
    buf_.push_back(cur_);
    if (!reported_) {
      start_ = cur_;
      started_raised_ = arm_raised(cur_);
      confirmed_ = was_raised_[0] = was_raised_[1] = was_bent_ = false;
    }
  }
  return found;
}

// Thesis mode: the raw frames, a per-frame pixel gate, a report when the movement ends.
bool GestureStream::moved_thesis(const BodyFrame& a, const BodyFrame& b) const {
  const GestureConfig& cfg = clf_->config();
  for (int j = 0; j < kWatched; ++j) {
    if (!present(a.joints, j) || !present(b.joints, j)) continue;  // a missing joint gives 0
    const double d = (xy(b.joints, j) - xy(a.joints, j)).norm();
    const bool trunk = j == body25::kNose || j == body25::kNeck;
    if (d > (trunk ? cfg.trunk_gate_px : cfg.gate_px)) return true;
  }
  return false;
}

bool GestureStream::feed_thesis(const BodyFrame& fr, std::vector<GestureResult>& out) {
  const GestureConfig& cfg = clf_->config();
  cur_ = fr;
  bool ended = false;
  if (has_prev_) {
    const bool mv = moved_thesis(prev_, fr);
    if (!recording_) {
      if (mv) {
        recording_ = true;
        started_raised_ = arm_raised(prev_);
        buf_.clear();
        buf_.push_back(prev_);
        buf_.push_back(fr);
        last_move_t_ = fr.t;
      }
    } else {
      buf_.push_back(fr);
      peak_ = std::max(peak_, static_cast<int>(buf_.size()));
      if (mv) last_move_t_ = fr.t;
      const double still_needed = arm_raised(fr) ? std::max(cfg.still_end_s, cfg.still_end_raised_s) : cfg.still_end_s;
      const bool still = fr.t - last_move_t_ >= still_needed;
      const bool too_long = fr.t - buf_.front().t >= cfg.max_gesture_s || static_cast<int>(buf_.size()) >= cfg.max_frames;
      if (still || too_long) ended = finish(out);
    }
  }
  prev_ = fr;
  prev_t_ = fr.t;
  has_prev_ = true;
  return ended;
}

bool GestureStream::flush(std::vector<GestureResult>& out) {
  if (!recording_) return false;
  return finish(out);
}

}  // namespace hri_intent
