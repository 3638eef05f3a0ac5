#include "hri_intent/gesture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hri_intent/posture.hpp"

namespace hri_intent {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The joints the gesture detector watches (thesis: 0..8).
constexpr int kWatched = 9;

bool present(const double* j, int i) { return joint_present(j + 3 * i, 0.0); }
Vec2 xy(const double* j, int i) { return Vec2(j[3 * i], j[3 * i + 1]); }

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// A part's reference vector per frame (missing -> held from the nearest valid frame).
std::vector<Vec2> track(const std::vector<BodyFrame>& f, int a, int b) {
  const size_t n = f.size();
  std::vector<Vec2> out(n, Vec2(kNaN, kNaN));
  for (size_t i = 0; i < n; ++i)
    if (present(f[i].joints, a) && present(f[i].joints, b)) out[i] = xy(f[i].joints, a) - xy(f[i].joints, b);
  for (size_t i = 1; i < n; ++i)
    if (!out[i].allFinite()) out[i] = out[i - 1];
  for (size_t i = n - 1; i-- > 0;)
    if (!out[i].allFinite()) out[i] = out[i + 1];
  return out;
}

struct PartSpec {
  unsigned part;
  int a, b;        // vector a - b
  bool vertical;   // only the y component moves the part (trunk)
};
}  // namespace

double body_scale_px(const double* j) {
  if (!present(j, body25::kRShoulder) || !present(j, body25::kLShoulder)) return kNaN;
  return (xy(j, body25::kRShoulder) - xy(j, body25::kLShoulder)).norm();
}

GestureClassifier::GestureClassifier(Classifier seg, std::vector<DiscreteHmm> models, int none, int end_symbol,
                                     GestureConfig cfg, std::vector<HighHandRule> rules)
    : seg_(std::move(seg)), models_(std::move(models)), bank_(models_), none_(none), end_symbol_(end_symbol), cfg_(cfg),
      rules_(std::move(rules)) {
  // bank_ has checked the HMMs: at least one, all over the same symbols
  if (classifier_n_features(seg_) != 5) throw InvalidArgument("segment classifier must take the 5 segment angles");
  if (none_ < -1 || none_ >= static_cast<int>(models_.size())) throw InvalidArgument("no-gesture model index out of range");
  const int symbols = models_[0].n_symbols();
  for (int c : classifier_classes(seg_))
    if (c < 0 || c >= symbols) throw InvalidArgument("segment label " + std::to_string(c) + " is not an HMM symbol");
  if (end_symbol_ >= symbols) throw InvalidArgument("end symbol is not an HMM symbol");
  if (!(cfg_.still_end_s > 0) || !(cfg_.max_gesture_s > cfg_.still_end_s) || cfg_.max_frames < 8)
    throw InvalidArgument("gesture config: need still_end_s > 0, max_gesture_s > still_end_s, max_frames >= 8");
  if (!(cfg_.window_s >= 0) || cfg_.window_frames < 1) throw InvalidArgument("gesture config: bad smoothing window");
  for (const auto& h : rules_)
    if (h.from < 0 || h.from >= n_models() || h.to < 0 || h.to >= n_models() || h.arm < 0 || h.arm > 1)
      throw InvalidArgument("high-hand rule: model index or arm out of range");
}

void GestureClassifier::apply_high_hand_rules(GestureResult& r, const std::vector<BodyFrame>& f, int first,
                                              int last) const {
  r.hmm_model = r.model;
  if (r.model < 0 || !std::isfinite(cfg_.wave_hand_above_shoulder_bw)) return;
  for (const auto& h : rules_) {
    if (h.from != r.model) continue;
    const int wrist = h.arm == 0 ? body25::kRWrist : body25::kLWrist;
    const int shoulder = h.arm == 0 ? body25::kRShoulder : body25::kLShoulder;
    double top = -std::numeric_limits<double>::infinity(), second = top;  // the two highest hands (widths)
    for (int i = first; i <= last; ++i) {
      const double w = body_scale_px(f[i].joints);
      if (!(w > 0) || !present(f[i].joints, wrist) || !present(f[i].joints, shoulder)) continue;
      const double above = (f[i].joints[3 * shoulder + 1] - f[i].joints[3 * wrist + 1]) / w;  // image y points down
      if (above > top) {
        second = top;
        top = above;
      } else if (above > second) {
        second = above;
      }
    }
    if (second > cfg_.wave_hand_above_shoulder_bw) r.model = h.to;
    return;
  }
}

std::vector<GestureSegment> GestureClassifier::segment(const std::vector<BodyFrame>& f) const {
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

  const PartSpec parts[3] = {{kRightArm, body25::kRWrist, body25::kRShoulder, false},
                             {kLeftArm, body25::kLWrist, body25::kLShoulder, false},
                             {kTrunk, body25::kNose, body25::kMidHip, true}};  // nose: see segment_angles.hpp
  std::vector<GestureSegment> per_part;
  for (const PartSpec& ps : parts) {
    const std::vector<Vec2> rel = track(f, ps.a, ps.b);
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
    segment_angles(f[s.begin].joints, f[s.end].joints, s.parts, cfg_.angles, s.angles);
    bool all_zero = true;
    for (double a : s.angles) all_zero = all_zero && a == 0.0;
    s.label = all_zero ? 0 : classifier_predict(seg_, s.angles);  // thesis: an all-zero row is label 0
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
    // With an end symbol (our models), immediate repeats are one movement: collapse them.
    if (end_symbol_ >= 0 && i > 0 && labels[i] == labels[i - 1]) continue;
    obs.push_back(labels[i]);
  }
  if (end_symbol_ >= 0) obs.push_back(end_symbol_);
  r.log_likelihoods.resize(models_.size());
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
  std::vector<GestureSegment> segs = segment(frames);
  std::vector<int> labels;
  labels.reserve(segs.size());
  for (const auto& s : segs) labels.push_back(s.label);
  GestureResult r = classify_labels(labels);
  r.segments = std::move(segs);
  if (!frames.empty()) apply_high_hand_rules(r, frames, 0, static_cast<int>(frames.size()) - 1);
  if (!frames.empty()) {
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
    if (end_symbol_ >= 0 && !labels.empty() && labels.back() == segs[k].label) {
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
    apply_high_hand_rules(r, frames, 0, static_cast<int>(frames.size()) - 1);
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
    apply_high_hand_rules(r, frames, segs[s0].begin, segs[s1].end);
    r.segments.assign(segs.begin() + s0, segs.begin() + s1 + 1);
    r.start_s = frames[segs[s0].begin].t;
    r.end_s = frames[segs[s1].end].t;
    out.push_back(std::move(r));
  }
  return out;
}

// ---------------------------------------------------------------- streaming

GestureStream::GestureStream(const GestureClassifier* c) : clf_(c) {
  if (c == nullptr) throw InvalidArgument("GestureStream needs a classifier");
  buf_.reserve(c->config().max_frames);
}

void GestureStream::reset() {
  buf_.clear();
  has_prev_ = recording_ = false;
}

bool GestureStream::moved(const BodyFrame& a, const BodyFrame& b) const {
  const GestureConfig& cfg = clf_->config();
  const double dt = cfg.thesis_compatible ? cfg.thesis_dt_s : b.t - a.t;
  for (int j = 0; j < kWatched; ++j) {
    if (!present(a.joints, j) || !present(b.joints, j)) continue;  // a missing joint gives 0
    const double d = (xy(b.joints, j) - xy(a.joints, j)).norm();
    const bool trunk = j == body25::kNose || j == body25::kNeck;
    if (cfg.thesis_compatible) {
      if (d > (trunk ? cfg.trunk_gate_px : cfg.gate_px)) return true;
    } else if (scale_px_ > 0 && dt > 0) {
      if (d / scale_px_ / dt > (trunk ? cfg.trunk_gate_bw_per_s : cfg.gate_bw_per_s)) return true;
    }
  }
  return false;
}

// An arm counts as raised when its wrist is less than half a shoulder width
// below its shoulder (hanging arms are about 0.7 widths below).
bool GestureStream::arm_raised(const BodyFrame& f) const {
  if (!(scale_px_ > 0)) return false;
  const int arms[2][2] = {{body25::kRWrist, body25::kRShoulder}, {body25::kLWrist, body25::kLShoulder}};
  for (const auto& a : arms)
    if (present(f.joints, a[0]) && present(f.joints, a[1]) && f.joints[3 * a[0] + 1] - f.joints[3 * a[1] + 1] < 0.5 * scale_px_)
      return true;
  return false;
}

bool GestureStream::finish(std::vector<GestureResult>& out) {
  out.clear();
  const bool lowering = clf_->config().ignore_lowering && started_raised_ && !buf_.empty() && !arm_raised(buf_.back());
  if (buf_.size() >= 3 && !lowering) {
    out = clf_->classify_all(buf_);
    for (auto& r : out) r.end_s = std::min(r.end_s, last_move_t_);
  }
  buf_.clear();
  recording_ = false;
  return !out.empty();
}

bool GestureStream::feed(const BodyFrame& fr, std::vector<GestureResult>& out) {
  const GestureConfig& cfg = clf_->config();
  if (!std::isfinite(fr.t) || (has_prev_ && !(fr.t > prev_.t))) {
    ++skipped_;
    return false;
  }
  const double w = body_scale_px(fr.joints);
  if (w > 0) scale_px_ = scale_px_ > 0 ? 0.9 * scale_px_ + 0.1 * w : w;  // slow: a body length, not a pose
  bool ended = false;
  if (has_prev_) {
    const bool mv = moved(prev_, fr);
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
  has_prev_ = true;
  return ended;
}

bool GestureStream::flush(std::vector<GestureResult>& out) {
  if (!recording_) return false;
  return finish(out);
}

}  // namespace hri_intent
