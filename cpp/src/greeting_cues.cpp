#include "hri_intent/greeting_cues.hpp"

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

void WaveSwing::update(double t, double x, bool measured) {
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
    } else {
      ++turns_;
      lo_ = std::min(lo_, ext_);
      hi_ = std::max(hi_, ext_);
    }
    last_turn_t_ = ext_t_;
    dir_ = -dir_;
    ext_ = x, ext_t_ = t;
  }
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

}  // namespace hri_intent
