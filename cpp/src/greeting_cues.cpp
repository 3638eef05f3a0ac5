#include "hri_intent/greeting_cues.hpp"

#include "hri_intent/common.hpp"
#include "hri_intent/posture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hri_intent {

void WaveSwing::reset() {
  live_ = false;
  dir_ = 0;
  turns_ = 0;
}

double WaveSwing::first_turn_t() const { return turns_ > 0 ? first_turn_t_ : std::numeric_limits<double>::quiet_NaN(); }

void WaveSwing::update(double t, double x, double y, bool measured) {
  if (!measured || !std::isfinite(x)) {
    if (live_ && t - last_t_ > p_.max_gap_s) reset();
    return;
  }
  if (!live_ || t - last_t_ > p_.max_gap_s) {
    reset();
    live_ = true;
    lo0_ = hi0_ = x;
    last_t_ = t;
    return;
  }
  last_t_ = t;
  if (dir_ == 0) {  // the first direction: once the wrist left its range by a swing
    lo0_ = std::min(lo0_, x);
    hi0_ = std::max(hi0_, x);
    if (x - lo0_ > p_.min_swing_bw) dir_ = 1;
    else if (hi0_ - x > p_.min_swing_bw) dir_ = -1;
    if (dir_ != 0) ext_ = x, ext_t_ = t;
    return;
  }
  if ((dir_ > 0 && x > ext_) || (dir_ < 0 && x < ext_)) {  // still going the same way
    ext_ = x, ext_t_ = t;
  } else if (std::abs(x - ext_) > p_.min_swing_bw) {  // turned back: the extreme was a turn
    const double half = ext_t_ - last_turn_t_;
    if (turns_ == 0 || half < p_.min_half_period_s || half > p_.max_half_period_s) {
      turns_ = 1;  // a first turn, or one out of rhythm: the count starts again from it
      first_turn_t_ = ext_t_;
      lo_ = hi_ = ext_;
      y_lo_ = y_hi_ = y;
    } else {
      ++turns_;
      lo_ = std::min(lo_, ext_);
      hi_ = std::max(hi_, ext_);
    }
    last_turn_t_ = ext_t_;
    dir_ = -dir_;
    ext_ = x, ext_t_ = t;
  }
  if (turns_ > 0) y_lo_ = std::min(y_lo_, y), y_hi_ = std::max(y_hi_, y);
  // No turn for longer than a slow wave's half period: the rhythm is lost.
  if (turns_ > 0 && t - last_turn_t_ > 2 * p_.max_half_period_s) turns_ = 0;
}

bool hands_joined_at_chest(const double rw[2], const double lw[2], const double rs[2], const double ls[2],
                           const JoinedHandsParams& p) {
  const double w = std::hypot(rs[0] - ls[0], rs[1] - ls[1]);
  if (!(w > 0)) return false;
  if (std::hypot(rw[0] - lw[0], rw[1] - lw[1]) > p.max_wrist_gap_bw * w) return false;
  const double mx = 0.5 * (rw[0] + lw[0]), my = 0.5 * (rw[1] + lw[1]);
  const double left = std::min(rs[0], ls[0]) - p.side_margin_bw * w,
               right = std::max(rs[0], ls[0]) + p.side_margin_bw * w;
  const double shoulders_y = 0.5 * (rs[1] + ls[1]);
  return mx >= left && mx <= right && my >= shoulders_y - p.max_above_shoulders_bw * w &&
         my <= shoulders_y + p.max_below_shoulders_bw * w;
}

void JoinedHandsHold::update(double t, bool joined, double x, double y) {
  if (!joined) {
    since_ = -1;
    return;
  }
  if (since_ >= 0 && std::hypot(x - x0_, y - y0_) <= p_.max_drift_bw) return;
  since_ = t;  // joined now, or moved away from where the hold began: a new hold
  x0_ = x, y0_ = y;
}

namespace {
// The core's joint rule (posture.hpp), with a positive confidence: a joint guessed at 0 is no measurement.
bool seen(const double* j, int i) { return joint_present(j + 3 * i, 0.0) && j[3 * i + 2] > 0; }
}  // namespace

GreetingCues::GreetingCues(GreetingCueParams p)
    : p_(p), swing_{WaveSwing(p.swing), WaveSwing(p.swing)}, hold_(p.joined) {}

void GreetingCues::reset() {
  swing_[0].reset();
  swing_[1].reset();
  hold_.reset();
  for (auto& arm : recent_)
    for (auto& q : arm) q = Sample{};
  for (auto& h : heights_) h = Heights{};
  wave_reported_ = pray_reported_ = false;
  wave_quiet_since_ = pray_quiet_since_ = -1;
}

void GreetingCues::update(double t, const double* j) {
  using namespace body25;
  const bool shoulders = seen(j, kRShoulder) && seen(j, kLShoulder);
  const double w =
      shoulders ? std::hypot(j[3 * kRShoulder] - j[3 * kLShoulder], j[3 * kRShoulder + 1] - j[3 * kLShoulder + 1])
                : 0.0;
  constexpr int kArm[2][2] = {{kRWrist, kRShoulder}, {kLWrist, kLShoulder}};
  recent_head_ = (recent_head_ + 1) % kSamples;
  heights_head_ = (heights_head_ + 1) % kHeights;
  Heights& height = heights_[heights_head_];
  height.t = t;
  for (int arm = 0; arm < 2; ++arm) {
    const int wr = kArm[arm][0], sh = kArm[arm][1];
    const bool ok = w > 0 && seen(j, wr) && seen(j, sh);
    height.seen[arm] = ok;
    height.up[arm] = ok && (j[3 * wr + 1] - j[3 * sh + 1]) / w < p_.other_hand_up_below_shoulder_bw;
    recent_[arm][recent_head_] = {t, ok ? (j[3 * wr] - j[3 * sh]) / w : 0.0,
                                  ok ? (j[3 * wr + 1] - j[3 * sh + 1]) / w : 0.0, ok};
    double sx = 0, sy = 0;
    int n = 0;
    for (int k = 0; k < kSamples; ++k) {
      const Sample& q = recent_[arm][(recent_head_ - k + kSamples) % kSamples];
      if (!q.ok || !(t - q.t < p_.smooth_s) || q.t > t) continue;
      sx += q.dx, sy += q.dy, ++n;
    }
    const double dy = n ? sy / n : 0.0;
    swing_[arm].update(t, n ? sx / n : 0.0, dy, ok && dy < p_.raised_below_shoulder_bw);  // image y points down
  }
  bool joined =
      w > 0 && seen(j, kRWrist) && seen(j, kLWrist) &&
      hands_joined_at_chest(j + 3 * kRWrist, j + 3 * kLWrist, j + 3 * kRShoulder, j + 3 * kLShoulder, p_.joined);
  const double mid_x = 0.5 * (j[3 * kRWrist] + j[3 * kLWrist]), mid_y = 0.5 * (j[3 * kRWrist + 1] + j[3 * kLWrist + 1]);
  for (int el : {kRElbow, kLElbow})
    if (joined && seen(j, el)) joined = j[3 * el + 1] - mid_y >= p_.wrists_above_elbows_bw * w;
  const double neck_x = 0.5 * (j[3 * kRShoulder] + j[3 * kLShoulder]),
               neck_y = 0.5 * (j[3 * kRShoulder + 1] + j[3 * kLShoulder + 1]);
  hold_.update(t, joined, joined ? (mid_x - neck_x) / w : 0.0, joined ? (mid_y - neck_y) / w : 0.0);
  // Episodes: a greeting's report is allowed again once its cue has been absent for episode_gap_s.
  const bool swinging_now = swing_[0].turns() > 0 || swing_[1].turns() > 0;
  if (swinging_now) wave_quiet_since_ = -1;
  else if (wave_quiet_since_ < 0) wave_quiet_since_ = t;
  if (wave_quiet_since_ >= 0 && t - wave_quiet_since_ >= p_.episode_gap_s) wave_reported_ = false;
  if (joined) pray_quiet_since_ = -1;
  else if (pray_quiet_since_ < 0) pray_quiet_since_ = t;
  if (pray_quiet_since_ >= 0 && t - pray_quiet_since_ >= p_.episode_gap_s) pray_reported_ = false;
}

GreetingCue GreetingCues::take(double t) {
  if (!wave_reported_ && (swing_[0].waving() || swing_[1].waving())) {
    wave_reported_ = true;
    const bool right = swing_[0].waving() && (!swing_[1].waving() || swing_[0].swing_bw() >= swing_[1].swing_bw());
    return right ? GreetingCue::WaveRight : GreetingCue::WaveLeft;
  }
  if (!pray_reported_ && hold_.held(t)) {
    pray_reported_ = true;
    return GreetingCue::Pray;
  }
  return GreetingCue::None;
}

double GreetingCues::start_of(GreetingCue c) const {
  switch (c) {
    case GreetingCue::WaveRight: return swing_[0].first_turn_t();
    case GreetingCue::WaveLeft: return swing_[1].first_turn_t();
    case GreetingCue::Pray: return hold_.since();
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

bool GreetingCues::other_hand_up(int arm, double t0, double t1) const {
  const int other = 1 - arm;
  int seen = 0, up = 0;
  for (const Heights& h : heights_) {
    if (!(h.t >= t0 && h.t <= t1) || !h.seen[other]) continue;
    ++seen;
    up += h.up[other];
  }
  return seen >= 3 && 2 * up > seen;
}

void GreetingCues::mark_reported(GreetingCue c) {
  if (c == GreetingCue::Pray) pray_reported_ = true;
  else if (c != GreetingCue::None) wave_reported_ = true;
}

}  // namespace hri_intent
