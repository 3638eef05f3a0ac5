#include "hri_intent/gesture_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gesture_joints.hpp"

namespace hri_intent {

namespace {
using detail::kNaN;
using detail::median;
using detail::present;
using detail::xy;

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
      if (c == AngleConvention::Published ? trunk_vector(f[i].joints, c, v) : head_over_shoulders(f[i].joints, v))
        out[i] = v;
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

GestureClassifier::GestureClassifier(Classifier seg, std::vector<DiscreteHmm> models, int none, int end_symbol,
                                     GestureConfig cfg, std::vector<HighHandRule> rules,
                                     const std::vector<std::string>& names, bool collapse_repeats)
    : seg_(std::move(seg)), bank_(models), none_(none), end_symbol_(end_symbol), cfg_(cfg), rules_(std::move(rules)),
      collapse_(collapse_repeats) {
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
      !(cfg_.filter_full_confidence > 0) || !(cfg_.jump_bw >= 0) || !(cfg_.jump_bw_per_s >= 0) ||
      !(cfg_.max_gap_s >= 0) || !(cfg_.speed_span_s > 0) ||
      !(cfg_.gate_close_fraction > 0 && cfg_.gate_close_fraction <= 1) || !(cfg_.min_move_bw >= 0) ||
      !(cfg_.hold_s >= 0) || cfg_.wave_swings < 1)
    throw InvalidArgument(
        "gesture config: filter cutoffs, confidence, span > 0; jump, gap, move, hold >= 0; "
        "0 < gate_close_fraction <= 1; wave_swings >= 1");
  if (!(cfg_.wave_min_swing_bw > 0) || cfg_.wave_min_turns < 2 || !(cfg_.wave_min_half_period_s >= 0) ||
      !(cfg_.wave_max_half_period_s > cfg_.wave_min_half_period_s) || !(cfg_.pray_hold_s >= 0) ||
      std::isnan(cfg_.handshake_other_hand_below_shoulder_bw))
    throw InvalidArgument(
        "gesture config: wave_min_swing_bw > 0, wave_min_turns >= 2, 0 <= wave_min_half_period_s < "
        "wave_max_half_period_s, pray_hold_s >= 0, handshake_other_hand_below_shoulder_bw a number");
  for (const auto& h : rules_)
    if (h.from < 0 || h.from >= n_models() || h.to < 0 || h.to >= n_models() || h.arm < 0 || h.arm > 1)
      throw InvalidArgument("high-hand rule: model index or arm out of range");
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
      else if (arm_carried_along(s.parts, s.angles)) s.label = kUnknownSegment;
      else s.label = label_of_part(s.parts, classifier_predict(seg_, s.angles));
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

GestureKind GestureClassifier::kind_of(int m) const {
  return m >= 0 && m < static_cast<int>(kinds_.size()) ? kinds_[m] : GestureKind::Other;
}

int GestureClassifier::model_of(GestureKind k) const {
  for (int m = 0; m < static_cast<int>(kinds_.size()); ++m)
    if (kinds_[m] == k) return m;
  return -1;
}

}  // namespace hri_intent
