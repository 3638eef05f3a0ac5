// Motion cues of greetings as a real camera sees them, which the segment HMMs
// cannot see on their own: a wave's side-to-side swing of the wrist about the
// elbow (wherever the hand is: beside the face, at the shoulder, over the
// head), and hands joined in front of the chest and held (a prayer).
// The stream (gesture_stream) feeds them its filtered frames; the cues are
// pure state machines over scalar inputs, testable alone.
#pragma once

namespace hri_intent {

/// Parameters of the wave swing (defaults: GestureConfig's wave_* fields).
struct WaveSwingParams {
  /// A swing counts once the wrist turned back by at least this much
  /// (hysteresis, shoulder widths): MediaPipe's wrist jitters by about 0.05 on
  /// a still arm; a natural wave swings 0.3-1.0.
  double min_swing_bw = 0.15;
  /// People wave at 1-4 Hz (the thesis recordings' slow waves at 0.6 Hz): the
  /// time between two turns of the wrist lies in this range (s).
  double min_half_period_s = 0.1;
  double max_half_period_s = 1.0;
  /// A wave: this many turns in a row, each within the half-period range.
  int min_turns = 3;
  /// A wrist unseen (or not raised) for longer than this restarts the count (s).
  double max_gap_s = 0.4;
};

/// The lateral swing of one arm's wrist. Feed it, per frame, the wrist's
/// horizontal position relative to its elbow (or shoulder) in shoulder widths
/// and whether the hand is up; it counts the turns of that position.
class WaveSwing {
 public:
  explicit WaveSwing(WaveSwingParams p = {}) : p_(p) {}
  void reset();
  /// One frame at time t (s). `measured`: the wrist (and the joint it is
  /// measured from) were seen this frame and the hand is raised; frames that
  /// are not measured leave the state alone until max_gap_s has passed.
  void update(double t, double x_bw, bool measured);
  /// Turns in a row at a waving rate, the last of them within
  /// max_half_period_s of the last measured frame.
  int turns() const { return turns_; }
  bool waving() const { return turns_ >= p_.min_turns; }
  /// Peak-to-peak swing of the turns counted (shoulder widths; 0 without turns).
  double swing_bw() const { return turns_ > 0 ? hi_ - lo_ : 0.0; }
  /// Time of the first of the turns counted (s; the wave's start), or NaN.
  double first_turn_t() const;

 private:
  WaveSwingParams p_;
  bool live_ = false;
  int dir_ = 0;                // +1 moving right, -1 moving left, 0 not yet known
  double ext_ = 0, ext_t_ = 0;  // the extreme since the last turn, and when
  double lo0_ = 0, hi0_ = 0;   // range before the first direction is known
  double last_t_ = 0;          // last measured frame
  double last_turn_t_ = 0;
  double first_turn_t_ = 0;
  int turns_ = 0;
  double lo_ = 0, hi_ = 0;  // range of the counted turns
};

/// Parameters of joined hands (defaults: GestureConfig's pray_* fields).
struct JoinedHandsParams {
  /// The wrists at most this far apart (shoulder widths); hands pressed
  /// together put MediaPipe's wrists 0.1-0.3 apart, clapping opens them wider
  /// between the claps.
  double max_wrist_gap_bw = 0.4;
  /// In front of the chest: the wrists' midpoint between the shoulders (with
  /// this margin, shoulder widths) and from this far above the shoulders (the
  /// chin) to this far below them (the lower chest).
  double side_margin_bw = 0.25;
  double max_above_shoulders_bw = 0.5;
  double max_below_shoulders_bw = 1.4;
  /// Held: the midpoint stays within this distance of where the hold began.
  double max_drift_bw = 0.25;
  double hold_s = 0.5;  ///< a prayer once joined and held this long (s)
};

/// Whether the hands are joined in front of the chest in one frame: wrists
/// (x, y px) and shoulders (x, y px); image y points down. Callers pass only
/// measured joints.
bool hands_joined_at_chest(const double r_wrist[2], const double l_wrist[2], const double r_shoulder[2],
                           const double l_shoulder[2], const JoinedHandsParams& p);

/// Joined hands held still: feed each frame whether the hands are joined and
/// their midpoint (shoulder widths, any origin fixed to the body).
class JoinedHandsHold {
 public:
  explicit JoinedHandsHold(JoinedHandsParams p = {}) : p_(p) {}
  void reset() { since_ = -1; }
  void update(double t, bool joined, double mid_x_bw, double mid_y_bw);
  /// Time the hold began (s), or -1 when the hands are not joined.
  double since() const { return since_; }
  bool held(double t) const { return since_ >= 0 && t - since_ >= p_.hold_s; }

 private:
  JoinedHandsParams p_;
  double since_ = -1;
  double x0_ = 0, y0_ = 0;
};

}  // namespace hri_intent
