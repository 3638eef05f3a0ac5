// The gesture detector's settings (classifier, landmark filter, stream).
#pragma once

#include <limits>

#include "hri_intent/greeting_cues.hpp"
#include "hri_intent/segment_angles.hpp"
#include "hri_intent/signal.hpp"

namespace hri_intent {

struct GestureConfig {
  /// true: the thesis's pixel gates per frame and a 0.1 s frame period
  /// (reproduces the 10 FPS / 640x480 behaviour); false: speeds in body
  /// widths (shoulder width) per second from the frames' timestamps, so the
  /// detector does not depend on image size, distance or frame rate.
  bool thesis_compatible = false;
  // ---- default mode: landmark filtering and the motion gate (unused in thesis mode)
  /// One Euro filter (Casiez et al., CHI 2012) per joint coordinate, on the
  /// frames' timestamps: cutoff (Hz) = filter_min_cutoff_hz + filter_beta *
  /// speed (shoulder widths / s), so a still joint is smoothed hard and a fast
  /// one follows with little lag. A joint's confidence c weighs its update
  /// (c / filter_full_confidence, capped at 1).
  double filter_min_cutoff_hz = 1.0;
  double filter_beta = 1.0;             ///< Hz per (shoulder width / s)
  double filter_d_cutoff_hz = 1.0;      ///< cutoff of the speed estimate the filter adapts to (Hz)
  double filter_full_confidence = 0.3;  ///< confidence from which a joint counts fully
  /// A joint further than jump_bw + jump_bw_per_s * dt from its filtered
  /// position is held back a frame: kept only if the next measurement
  /// confirms it (a real fast move), dropped otherwise (a one-frame glitch).
  double jump_bw = 0.5;
  double jump_bw_per_s = 5.0;
  double max_gap_s = 0.3;         ///< gaps of a joint up to this long are bridged linearly (s)
  double speed_span_s = 0.3;      ///< speeds are displacements over this span of filtered frames (s)
  double gate_close_fraction = 0.5;  ///< hysteresis: a movement stays open down to this fraction of the gates
  /// A movement counts (is classified) only once a watched joint has moved
  /// this far from the movement's start pose (shoulder widths).
  double min_move_bw = 0.2;
  /// Early report of a handshake (its hand held raised and still), a bow or a
  /// prayer (the whole pose held still) after this long (s).
  double hold_s = 0.5;
  /// Early report of a wave: this many forearm swings of its arm recognised.
  int wave_swings = 2;
  double gate_px = 30.0;             ///< thesis: per-frame move that counts (px)
  double trunk_gate_px = 20.0;       ///< thesis: same for the trunk reference joint (px)
  double thesis_dt_s = 0.1;          ///< thesis: frame period (s)
  double gate_bw_per_s =
      1.0;  ///< default: arm joint speed (relative to its shoulder) that opens a movement (shoulder widths / s)
  double trunk_gate_bw_per_s = 0.35;  ///< default: same for the head's height over the shoulders
  double still_end_s = 0.7;  ///< a gesture ends after this long without gated movement (s; thesis 2)
  /// ... or after this long while an arm is still raised (a wave pausing, a
  /// hand held out for a handshake) or, in the default mode, the trunk is
  /// still bent (the hold of a bow); <= still_end_s means the same rule.
  double still_end_raised_s = 2.0;
  /// A movement that starts with an arm already raised and ends with both arms
  /// down is the end of an earlier gesture (lowering a held hand), not a new one.
  bool ignore_lowering = true;
  double max_gesture_s = 15.0;  ///< longer movements are cut and classified (bounded memory)
  int max_frames = 1024;  ///< hard bound on buffered frames per person
  Window window = Window::Bartlett;  ///< smoothing window (thesis choice)
  double window_s = 0.5;  ///< smoothing window length (s); thesis mode: window_frames
  int window_frames = 5;
  double min_segment_bw = 0.2;  ///< a segment must move its joint at least this far (shoulder widths)
  AngleConvention angles = AngleConvention::Geometric;  ///< thesis mode: Published
  double reject_margin = 0.0;  ///< best minus second log-likelihood below this -> no gesture
  double min_loglik_per_symbol = -12.0;  ///< mean log-likelihood per symbol below this -> no gesture
  /// One movement may hold several gestures (bows in a row): its label
  /// sequence is split where that raises the summed log-likelihood by more
  /// than this per extra gesture (nats); +inf keeps one gesture per movement.
  /// A finite penalty turns the stream's early reports off (it needs the whole movement).
  double split_penalty = std::numeric_limits<double>::infinity();
  /// The hand height tells an arm's wave from its handshake: a handshake
  /// whose hand rose more than this far above its shoulder (shoulder widths,
  /// second-highest frame) is that arm's wave (a wave done fast swings during
  /// the raise and segments like a handshake: thesis Fig. 5.11), and a wave
  /// whose hand never did is that arm's handshake (a handshake's shaking
  /// segments like a forearm swing). Either whose hand never came up to
  /// half a width below its shoulder is no greeting (an arm swinging while
  /// walking). +inf disables all three (thesis mode).
  // These defaults are also the package's: python/hri_intent/gestures.py's GestureConfig reads them.
  double wave_hand_above_shoulder_bw = 0.5;
  /// The greeting cues (greeting_cues.hpp; default mode): a wave swing's turns of at least
  /// wave_min_swing_bw (shoulder widths), wave_min_turns of them in a row, each
  /// wave_min_half_period_s..wave_max_half_period_s after the last; a prayer once the hands are held joined
  /// pray_hold_s; no handshake while the other wrist is up less than
  /// handshake_other_hand_below_shoulder_bw below its shoulder. The defaults (and their reasons) are the cues'.
  double wave_min_swing_bw = WaveSwingParams{}.min_swing_bw;
  int wave_min_turns = WaveSwingParams{}.min_turns;
  double wave_min_half_period_s = WaveSwingParams{}.min_half_period_s;
  double wave_max_half_period_s = WaveSwingParams{}.max_half_period_s;
  double pray_hold_s = JoinedHandsParams{}.hold_s;
  double handshake_other_hand_below_shoulder_bw = GreetingCueParams{}.other_hand_up_below_shoulder_bw;
};

}  // namespace hri_intent
