// C++ tests of the greeting cues alone: the wave swing on sampled sine
// swings (rate, amplitude, jitter, gaps) and joined hands in one frame and held.
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "harness.hpp"
#include "hri_intent/common.hpp"
#include "hri_intent/greeting_cues.hpp"

using namespace hri_intent;

namespace {

// The turns counted after feeding a swing x(t) = amp/2 * sin(2 pi f t) for `seconds` at `fps`,
// plus Gaussian jitter of `jitter_bw` (shoulder widths).
int turns_of_sine(double f_hz, double amp_bw, double fps, double seconds, double jitter_bw = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, jitter_bw > 0 ? jitter_bw : 1.0);
  WaveSwing w;
  int best = 0;
  for (int k = 0; k < static_cast<int>(seconds * fps); ++k) {
    const double t = k / fps;
    const double x = 0.5 * amp_bw * std::sin(2 * kPi * f_hz * t) + (jitter_bw > 0 ? jitter_bw * noise(rng) : 0.0);
    w.update(t, x, 0.0, true);
    best = std::max(best, w.turns());
  }
  return best;
}

void wave_swing_counts_turns_at_waving_rates() {
  // 2 Hz, 0.5 shoulder widths peak to peak, 30 FPS, 2 s: 8 turns (two per period).
  CHECK(turns_of_sine(2.0, 0.5, 30, 2.0) >= 7);
  CHECK(turns_of_sine(1.0, 0.4, 15, 3.0) >= 5);
  CHECK(turns_of_sine(0.6, 0.8, 10, 4.0) >= 3);  // the thesis's slow waves at 10 FPS
  CHECK(turns_of_sine(3.0, 0.5, 30, 2.0) >= 7);
}

void wave_swing_ignores_jitter_small_swings_and_slow_drifts() {
  CHECK(turns_of_sine(2.0, 0.0, 30, 20.0, 0.03) < 3);  // a still wrist with MediaPipe-like jitter
  CHECK(turns_of_sine(2.0, 0.08, 30, 5.0) == 0);       // a swing under the hysteresis
  CHECK(turns_of_sine(0.2, 1.0, 30, 15.0) < 2);        // an arm moving back and forth every 2.5 s
  CHECK(turns_of_sine(5.0, 0.6, 60, 3.0) < 2);         // faster than people wave (and jitter)
}

void wave_swing_restarts_after_a_gap_and_reports_its_start() {
  WaveSwing w;
  for (int k = 0; k < 60; ++k) w.update(k / 30.0, 0.25 * std::sin(2 * kPi * 2.0 * k / 30.0), 0.0, true);
  CHECK(w.waving());
  // The first turn is the first maximum at t = 1/8 s.
  CHECK(std::abs(w.first_turn_t() - 0.125) < 0.05);
  CHECK_NEAR(w.swing_bw(), 0.5, 0.05);
  w.update(2.1, std::nan(""), 0.0, false);  // unseen for 0.1 s: kept
  CHECK(w.waving());
  w.update(2.6, std::nan(""), 0.0, false);  // unseen for more than max_gap_s: gone
  CHECK(!w.waving());
  CHECK(std::isnan(w.first_turn_t()));
}

void joined_hands_in_front_of_the_chest() {
  const double rs[2] = {200, 200}, ls[2] = {300, 200};  // shoulders 100 px apart, y down
  const JoinedHandsParams p;
  const double rw[2] = {245, 280}, lw[2] = {258, 282};
  CHECK(hands_joined_at_chest(rw, lw, rs, ls, p));
  const double apart[2] = {300, 282};  // wrists 55 px apart: not joined
  CHECK(!hands_joined_at_chest(rw, apart, rs, ls, p));
  const double low_r[2] = {245, 360}, low_l[2] = {255, 360};  // 1.6 widths below the shoulders: at the belly
  CHECK(!hands_joined_at_chest(low_r, low_l, rs, ls, p));
  const double side_r[2] = {360, 250}, side_l[2] = {370, 252};  // beside the body
  CHECK(!hands_joined_at_chest(side_r, side_l, rs, ls, p));
}

void joined_hands_held_still_only() {
  JoinedHandsHold h;
  for (int k = 0; k <= 15; ++k) h.update(k / 30.0, true, 0.5, 0.8);
  CHECK(h.held(15 / 30.0));
  CHECK(!h.held(14 / 30.0) || h.since() == 0.0);
  h.update(16 / 30.0, true, 0.5, 1.2);  // moved by 0.4 widths: a new hold
  CHECK(!h.held(16 / 30.0));
  h.update(17 / 30.0, false, 0.5, 1.2);
  CHECK(h.since() < 0);
  // Clapping: joined for 3 frames in every 10 never holds.
  JoinedHandsHold c;
  bool ever = false;
  for (int k = 0; k < 300; ++k) {
    c.update(k / 30.0, k % 10 < 3, 0.5, 0.8);
    ever = ever || c.held(k / 30.0);
  }
  CHECK(!ever);
}

// A frontal upper body (px, y down): shoulders 100 px apart at y = 200, elbows hanging at y = 280.
struct Body {
  double j[75] = {};
  void set(int k, double x, double y) { j[3 * k] = x, j[3 * k + 1] = y, j[3 * k + 2] = 0.9; }
  Body() {
    set(body25::kNeck, 250, 200);
    set(body25::kRShoulder, 200, 200);
    set(body25::kLShoulder, 300, 200);
    set(body25::kRElbow, 190, 280);
    set(body25::kLElbow, 310, 280);
    set(body25::kRWrist, 185, 360);
    set(body25::kLWrist, 315, 360);
  }
};

// `seconds` at 30 FPS of a body whose right (and, if `both`, left) wrist is raised beside the head and swings
// `amp_px` peak to peak at 2 Hz; returns the cues' reports as (t, cue).
std::vector<std::pair<double, GreetingCue>> wave(GreetingCues& c, double t0, double seconds, double amp_px,
                                                 double left_amp_px = 0, double rise_px = 0) {
  std::vector<std::pair<double, GreetingCue>> out;
  for (int k = 0; k < static_cast<int>(seconds * 30); ++k) {
    const double t = t0 + k / 30.0, s = std::sin(2 * kPi * 2.0 * (t - t0));
    Body b;
    b.set(body25::kRWrist, 170 + 0.5 * amp_px * s, 180 + 0.5 * rise_px * s);
    if (left_amp_px > 0) b.set(body25::kLWrist, 330 + 0.5 * left_amp_px * s, 180);
    c.update(t, b.j);
    const GreetingCue g = c.take(t);
    if (g != GreetingCue::None) out.emplace_back(t, g);
  }
  return out;
}

void cues_report_a_wave_once_and_again_after_a_pause() {
  GreetingCues c;
  auto r = wave(c, 0.0, 10.0, 30);  // a wave of 10 s, 0.3 shoulder widths
  CHECK(r.size() == 1);
  CHECK(!r.empty() && r[0].second == GreetingCue::WaveRight && r[0].first < 1.5);
  for (int k = 0; k < 60; ++k) {  // 2 s with the arm down
    Body b;
    c.update(10.0 + k / 30.0, b.j);
    CHECK(c.take(10.0 + k / 30.0) == GreetingCue::None);
  }
  r = wave(c, 12.0, 3.0, 30);
  CHECK(r.size() == 1);
}

void cues_answer_a_wave_with_both_hands_once_by_the_arm_that_swings_more() {
  GreetingCues c;
  auto r = wave(c, 0.0, 4.0, 25, 60);
  CHECK(r.size() == 1);
  CHECK(!r.empty() && r[0].second == GreetingCue::WaveLeft);
}

void cues_ignore_a_hand_moving_up_and_down_as_much_as_sideways() {
  GreetingCues c;
  CHECK(wave(c, 0.0, 5.0, 30, 0, 40).empty());  // signing, talking with the hands
  GreetingCues low;  // the same swing with the hand at the belly: not raised
  std::vector<std::pair<double, GreetingCue>> out;
  for (int k = 0; k < 150; ++k) {
    Body b;
    b.set(body25::kRWrist, 220 + 15 * std::sin(2 * kPi * 2.0 * k / 30.0), 330);
    low.update(k / 30.0, b.j);
    CHECK(low.take(k / 30.0) == GreetingCue::None);
  }
}

void cues_report_hands_joined_at_the_chest_held_but_not_clasped_at_rest() {
  GreetingCues c;
  int prays = 0;
  for (int k = 0; k < 60; ++k) {  // hands pressed together under the chin for 2 s, from the first frame
    Body b;
    b.set(body25::kRWrist, 244, 240);
    b.set(body25::kLWrist, 256, 240);
    c.update(k / 30.0, b.j);
    if (c.take(k / 30.0) == GreetingCue::Pray) {
      ++prays;
      CHECK(k / 30.0 >= 0.5 && k / 30.0 < 0.6);
    }
  }
  CHECK(prays == 1);
  GreetingCues rest;  // hands clasped in front of the belly, below the elbows
  for (int k = 0; k < 60; ++k) {
    Body b;
    b.set(body25::kRWrist, 244, 320);
    b.set(body25::kLWrist, 256, 320);
    rest.update(k / 30.0, b.j);
    CHECK(rest.take(k / 30.0) == GreetingCue::None);
  }
}

}  // namespace

int main() {
  cues_report_a_wave_once_and_again_after_a_pause();
  cues_answer_a_wave_with_both_hands_once_by_the_arm_that_swings_more();
  cues_ignore_a_hand_moving_up_and_down_as_much_as_sideways();
  cues_report_hands_joined_at_the_chest_held_but_not_clasped_at_rest();
  wave_swing_counts_turns_at_waving_rates();
  wave_swing_ignores_jitter_small_swings_and_slow_drifts();
  wave_swing_restarts_after_a_gap_and_reports_its_start();
  joined_hands_in_front_of_the_chest();
  joined_hands_held_still_only();
  return test::finish("test_greeting_cues");
}
