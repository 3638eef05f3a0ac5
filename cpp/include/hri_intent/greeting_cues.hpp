// Motion cues of greetings as a real camera sees them, which the segment HMMs
// cannot see on their own: a wave's side-to-side swing of the wrist about the
// elbow (wherever the hand is: beside the face, at the shoulder, over the
// head), and hands joined in front of the chest and held (a prayer).
// The stream (gesture_stream) feeds GreetingCues each frame's filtered joints;
// WaveSwing and JoinedHandsHold are pure state machines over scalar inputs,
// testable alone.
#pragma once

#include <cmath>

namespace hri_intent {

/// Parameters of the wave swing (GestureConfig's wave_* keys take their defaults from here).
struct WaveSwingParams {
  /// A swing counts once the wrist turned back by at least this much
  /// (hysteresis, shoulder widths): MediaPipe's wrist jitters by 0.02-0.05 on
  /// a still arm; a wave pivoting at the wrist moves it 0.13-0.3, one
  /// pivoting at the elbow 0.5-1.0.
  double min_swing_bw = 0.1;
  /// People wave at 0.5-3.3 Hz (natural waves 1.5-3, the thesis recordings' slow
  /// ones 0.6): the time between two turns of the wrist lies in this range (s).
  /// Turns of jitter come a frame or two apart (0.1 s at 10 FPS).
  double min_half_period_s = 0.15;
  double max_half_period_s = 1.0;
  /// A wave: this many turns in a row, each within the half-period range.
  int min_turns = 4;
  /// A wrist unseen (or not raised) for longer than this restarts the count (s).
  double max_gap_s = 0.4;
  /// A wave swings sideways at about one height: the wrist's vertical range
  /// over the counted turns is at most this fraction of their lateral swing
  /// (natural waves 0.2-0.5; signing and talking hands move up and down as much
  /// as sideways, and so does a still wrist's jitter).
  double max_rise_per_swing = 0.6;
  /// A wave swings beside the head: the middle of the swing lies at most this far to the side of the
  /// shoulder (shoulder widths; natural waves 0.3-0.6, the thesis's wide waves 0.8; an arm stretched
  /// sideways to point, whose wrist only jitters, 1.3).
  double max_swing_centre_bw = 0.9;
};

/// The lateral swing of one arm's wrist. Feed it, per frame, the wrist's
/// position relative to its shoulder in shoulder widths and whether the hand
/// is up; it counts the turns of the horizontal position.
class WaveSwing {
 public:
  explicit WaveSwing(WaveSwingParams p = {}) : p_(p) {}
  void reset();
  /// One frame at time t (s). `measured`: the wrist (and the joint it is
  /// measured from) were seen this frame and the hand is raised; frames that
  /// are not measured leave the state alone until max_gap_s has passed.
  void update(double t, double x_bw, double y_bw, bool measured);
  /// Turns in a row at a waving rate, the last of them within
  /// max_half_period_s of the last measured frame.
  int turns() const { return turns_; }
  bool waving() const { return turns_ >= p_.min_turns && swings_like_a_wave(); }
  /// The swing begun: two turns of at least twice min_swing_bw (no jitter) with a wave's shape; enough
  /// to tell that a hand the HMMs take for a handshake is waving.
  bool swinging() const { return turns_ >= 2 && hi_ - lo_ >= 2 * p_.min_swing_bw && swings_like_a_wave(); }
  /// Peak-to-peak swing of the turns counted (shoulder widths; 0 without turns).
  double swing_bw() const { return turns_ > 0 ? hi_ - lo_ : 0.0; }
  /// Time of the first of the turns counted (s; the wave's start), or NaN.
  double first_turn_t() const;

 private:
  bool swings_like_a_wave() const {  // sideways at one height, beside the head
    return y_hi_ - y_lo_ <= p_.max_rise_per_swing * (hi_ - lo_) &&
           std::abs(0.5 * (lo_ + hi_)) <= p_.max_swing_centre_bw;
  }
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
  double y_lo_ = 0, y_hi_ = 0;  // the wrist's height range since the first counted turn
};

/// Parameters of joined hands (GestureConfig's pray_hold_s takes its default from here).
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

/// What the cues recognise (GreetingCues::take).
enum class GreetingCue { None, WaveRight, WaveLeft, Pray };

/// Parameters of GreetingCues.
struct GreetingCueParams {
  WaveSwingParams swing;
  JoinedHandsParams joined;
  /// An arm is raised when its wrist is less than this far below its shoulder (shoulder widths).
  double raised_below_shoulder_bw = 0.5;
  /// Joined hands of a prayer are raised: the wrists at least this far above the elbows (shoulder widths;
  /// hands clasped at rest hang below them).
  double wrists_above_elbows_bw = 0.1;
  double episode_gap_s = 1.0;  ///< a greeting ends after this long without its cue (s)
  /// The wrist's position is averaged over this span before the swing is counted (s): white jitter
  /// shrinks by about the square root of the frames in it, a 3 Hz swing by less than a tenth.
  double smooth_s = 0.1;
  /// A handshake is made with one hand: the other wrist held higher than this below its shoulder (shoulder
  /// widths: in front of the chest) in most of the movement's frames makes it a two-handed movement
  /// (signing, talking with the hands, clapping), not a handshake. An arm at rest hangs 1.2-1.5 below.
  double other_hand_up_below_shoulder_bw = 0.8;
};

/// Both arms' swings and the joined hands of one person, with one report per
/// greeting: a wave is due when an arm waves (both arms: the one that swings
/// more) and no wave was reported since the swinging last stopped for
/// episode_gap_s; a prayer when the hands are held joined and none was
/// reported since they last parted for episode_gap_s.
class GreetingCues {
 public:
  explicit GreetingCues(GreetingCueParams p = {});
  void reset();
  /// One frame at t (s): BODY_25 joints (x_px, y_px, c); a joint counts only with c > 0.
  void update(double t, const double* joints);
  /// The greeting recognised now and not yet reported in its episode (marked
  /// reported), or None.
  GreetingCue take(double t);
  /// An arm swinging like a wave (WaveSwing::swinging): no handshake.
  bool swinging(int arm) const { return swing_[arm].swinging(); }
  /// The hands joined at the chest now.
  bool joined() const { return hold_.since() >= 0; }
  /// When the cue's greeting began (s): the first counted turn of the arm, or the start of the hold.
  double start_of(GreetingCue c) const;
  /// The greeting was reported by other means (the HMMs): no second report in its episode.
  void mark_reported(GreetingCue c);
  /// Whether a greeting of this kind was reported in the current episode.
  bool reported(GreetingCue c) const { return c == GreetingCue::Pray ? pray_reported_ : wave_reported_; }
  /// Whether the hand of the arm other than `arm` was up in front of the chest
  /// (other_hand_up_below_shoulder_bw) in more than half of the frames between t0 and t1 (s) where it was seen,
  /// at least three of them; the last kHeights frames are kept.
  bool other_hand_up(int arm, double t0, double t1) const;

 private:
  struct Sample {
    double t = 0, dx = 0, dy = 0;
    bool ok = false;
  };
  static constexpr int kSamples = 8;  // recent wrist samples per arm (smooth_s at up to 60 FPS)
  struct Heights {  // per frame and arm: the wrist seen, and up in front of the chest
    double t = -1;
    bool seen[2] = {false, false}, up[2] = {false, false};
  };
  static constexpr int kHeights = 256;  // 8.5 s at 30 FPS: a handshake's movement, with room
  Heights heights_[kHeights];
  int heights_head_ = 0;
  GreetingCueParams p_;
  Sample recent_[2][kSamples];
  int recent_head_ = 0;
  WaveSwing swing_[2];
  JoinedHandsHold hold_;
  bool wave_reported_ = false, pray_reported_ = false;
  double wave_quiet_since_ = -1, pray_quiet_since_ = -1;  // no swing / no joined hands since (s), -1 = active
};

}  // namespace hri_intent
