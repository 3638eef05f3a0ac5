#include "hri_intent/gesture_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gesture_joints.hpp"

namespace hri_intent {

namespace {
using detail::kArms;
using detail::kNaN;
using detail::kRaisedBelowShoulderBw;
using detail::present;
using detail::xy;

// The joints the gesture detector watches (thesis: 0..8).
constexpr int kWatched = 9;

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

namespace {
GreetingCueParams cue_params(const GestureConfig& c) {
  GreetingCueParams p;
  p.swing.min_swing_bw = c.wave_min_swing_bw;
  p.swing.min_turns = c.wave_min_turns;
  p.swing.min_half_period_s = c.wave_min_half_period_s;
  p.swing.max_half_period_s = c.wave_max_half_period_s;
  p.joined.hold_s = c.pray_hold_s;
  p.other_hand_up_below_shoulder_bw = c.handshake_other_hand_below_shoulder_bw;
  return p;
}
}  // namespace

GestureStream::GestureStream(const GestureClassifier* c)
    : clf_(required(c)), filter_(clf_->config()), cues_(cue_params(clf_->config())) {
  buf_.reserve(c->config().max_frames);
  ring_.resize(kRing);
  cues_on_ = !clf_->config().thesis_compatible && clf_->model_of(GestureKind::WaveRight) >= 0;
}

void GestureStream::reset() {
  buf_.clear();
  has_prev_ = recording_ = confirmed_ = reported_ = continues_ = was_bent_ = false;
  was_raised_[0] = was_raised_[1] = seen_raised_[0] = seen_raised_[1] = false;
  ring_n_ = 0;
  filter_.reset();
  cues_.reset();
  noise_ = Noise{};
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
    if (channel(f, c, a) && channel(start_, c, b) && (a - b).norm() > clf_->config().min_move_bw * scale_px_)
      return true;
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

// Default mode (thesis mode: feed_thesis): the filtered frames through the
// motion gate; a movement is reported early once recognisable, else when it ends.
bool GestureStream::feed(const BodyFrame& fr, std::vector<GestureResult>& out) {
  if (!std::isfinite(fr.t) || (has_prev_ && !(fr.t > prev_t_))) {
    ++skipped_;
    return false;
  }
  follow_body_scale(fr);
  if (clf_->config().thesis_compatible) return feed_thesis(fr, out);
  if (cues_on()) cues_.update(fr.t, fr.joints);
  keep_filtered(fr);
  const Motion m = measure_motion();
  note_stillness(m);
  out.clear();
  if (!recording_) {
    continues_ = continues_ && arm_raised(cur_);  // the hands came down: the gesture is over
    if (m.open) begin_movement(m.first);
  } else {
    extend_movement(m.moving);
  }
  if (recording_) {
    peak_ = std::max(peak_, static_cast<int>(buf_.size()));
    note_pose();
    const bool found = confirmed_ && !reported_ && try_early(out);
    end_or_cut(found, out);
  }
  return answer_with_cues(fr.t, out);
}

void GestureStream::follow_body_scale(const BodyFrame& fr) {
  const double w = body_scale_px(fr.joints);
  if (w > 0) scale_px_ = scale_px_ > 0 ? 0.9 * scale_px_ + 0.1 * w : w;  // slow: a body length, not a pose
}

// The frame filtered into cur_, the gaps the filter closed bridged in the
// frames kept, cur_ appended to the ring.
void GestureStream::keep_filtered(const BodyFrame& fr) {
  filter_.filter(fr, scale_px_, cur_);
  for (int i = 0; i < filter_.n_bridges(); ++i) bridge(filter_.bridge(i));
  ring_head_ = (ring_head_ + 1) % kRing;
  ring_[ring_head_] = cur_;
  ring_n_ = std::min(ring_n_ + 1, kRing);
  prev_t_ = fr.t;
  has_prev_ = true;
}

double GestureStream::gate(int c) const {
  const GestureConfig& cfg = clf_->config();
  return c == kHeadChannel ? cfg.trunk_gate_bw_per_s : cfg.gate_bw_per_s;
}

// The pose estimator's noise sets a floor under the opening level: a
// multiple of the channel's RMS speed outside movements (not under the
// closing level: a movement under way is not cut short by it).
double GestureStream::noise_floor(int c) const { return kNoiseFloorRms * std::sqrt(noise_.ms[c]); }

// The noise estimate: the mean square speed of each channel outside
// movements (clipped at the configured gate, so a gesture's onset adds
// little), over about kNoiseTauS; a channel's first speed starts it, so a
// noisy start opens no movement before the noise is known.
void GestureStream::learn_noise(const double v[kChannels]) {
  if (!recording_) {
    const double a = std::min(1.0, std::max(0.0, (cur_.t - noise_.t) / kNoiseTauS));
    for (int c = 0; c < kChannels; ++c) {
      if (!std::isfinite(v[c])) continue;
      const double x = std::min(v[c], gate(c));
      noise_.ms[c] = noise_.seen[c] ? noise_.ms[c] + a * (x * x - noise_.ms[c]) : x * x;
      noise_.seen[c] = true;
    }
  }
  noise_.t = cur_.t;
}

GestureStream::Motion GestureStream::measure_motion() {
  const GestureConfig& cfg = clf_->config();
  Motion m;
  speeds(m.speed);
  learn_noise(m.speed);
  m.open = m.moving = false;
  for (int c = 0; c < kChannels; ++c) {
    if (!std::isfinite(m.speed[c])) continue;
    m.open = m.open || m.speed[c] > std::max(gate(c), noise_floor(c));
    m.moving = m.moving || m.speed[c] > cfg.gate_close_fraction * gate(c);
  }
  // A slow bow: the head's height over kSlowSpan, against the closing level
  // (and the noise floor, scaled to the longer span: the same noise
  // displacement over kSlowSpanS is a lower speed).
  const int slow_ref = ring_reference(cur_.t, kSlowSpanS);
  Vec2 h_now, h_then;
  const double slow_level =
      std::max(cfg.gate_close_fraction * gate(kHeadChannel), noise_floor(kHeadChannel) * cfg.speed_span_s / kSlowSpanS);
  const bool slow = !m.open && ring_n_ > 1 && cur_.t - ring_at(slow_ref).t >= kSlowSpanS - 1e-9 &&
                    channel(cur_, kHeadChannel, h_now) && channel(ring_at(slow_ref), kHeadChannel, h_then) &&
                    (h_now - h_then).norm() / scale_px_ / (cur_.t - ring_at(slow_ref).t) > slow_level;
  m.open = m.open || slow;
  // A movement opening now began at the frame its speed was measured from.
  m.first = slow ? slow_ref : ring_reference(cur_.t, cfg.speed_span_s);
  return m;
}

// Since when nothing moves, and since when each hand is held raised and still.
void GestureStream::note_stillness(const Motion& m) {
  const GestureConfig& cfg = clf_->config();
  if (m.moving) still_since_ = -1;
  else if (still_since_ < 0) still_since_ = cur_.t;
  for (int arm = 0; arm < 2; ++arm) {
    const double s = m.speed[2 * arm];
    const bool held = arm_raised(cur_, arm) && std::isfinite(s) && s <= cfg.gate_close_fraction * cfg.gate_bw_per_s;
    if (!held) held_since_[arm] = -1;
    else if (held_since_[arm] < 0) held_since_[arm] = cur_.t;
  }
}

// A movement opens with the ring's frames from `first` back (its start pose) to cur_.
void GestureStream::begin_movement(int first) {
  recording_ = true;
  confirmed_ = false;
  buf_.clear();
  for (int k = first; k >= 0; --k) buf_.push_back(ring_at(k));
  start_ = buf_.front();
  started_raised_ = arm_raised(start_);
  was_raised_[0] = was_raised_[1] = was_bent_ = false;
  reported_ = continues_ && started_raised_;
  last_move_t_ = cur_.t;
}

void GestureStream::extend_movement(bool moving) {
  buf_.push_back(cur_);
  if (moving) last_move_t_ = cur_.t;
}

// What the movement has done so far: moved from its start pose, raised an
// arm, bent the trunk, and where each arm was when last seen.
void GestureStream::note_pose() {
  confirmed_ = confirmed_ || displaced(cur_);
  for (int arm = 0; arm < 2; ++arm) {
    if (present(cur_.joints, kArms[arm].wrist) && present(cur_.joints, kArms[arm].shoulder))
      seen_raised_[arm] = arm_raised(cur_, arm);
    was_raised_[arm] = was_raised_[arm] || arm_raised(cur_, arm);
  }
  was_bent_ = was_bent_ || bent(cur_);
}

// The movement ends after being still long enough (decided then unless
// `found` already reported it on this frame); one that lasts too long is
// decided at the cut when it cannot be reported early, else followed on.
bool GestureStream::end_or_cut(bool found, std::vector<GestureResult>& out) {
  const GestureConfig& cfg = clf_->config();
  // A pause with an arm raised or the trunk bent (the hold of a bow) is part of the gesture.
  const bool away = arm_raised(cur_) || bent(cur_);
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
      const bool too_long =
          fr.t - buf_.front().t >= cfg.max_gesture_s || static_cast<int>(buf_.size()) >= cfg.max_frames;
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
