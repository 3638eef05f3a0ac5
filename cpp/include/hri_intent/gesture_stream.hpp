// The per-person streaming gesture detector: the landmark filter, the motion
// gate, early reports and the movement's end, over a GestureClassifier.
#pragma once

#include <vector>

#include "hri_intent/body_frame.hpp"
#include "hri_intent/common.hpp"
#include "hri_intent/gesture_classifier.hpp"
#include "hri_intent/gesture_config.hpp"
#include "hri_intent/landmark_filter.hpp"

namespace hri_intent {

/// Per-person streaming detector: feed one frame at a time.
///
/// Default mode, per frame: every joint is filtered (One Euro, confidence
/// weighted; one-frame jumps held back until confirmed; gaps up to
/// max_gap_s bridged linearly in the frames kept); the gate watches each
/// elbow and wrist relative to its shoulder and the head's height over the
/// shoulders (speeds over speed_span_s, in shoulder widths / s). A movement
/// opens when a speed passes its gate (or the head's height changes faster
/// than the gate's closing level over kSlowSpanS: a slow bow), begins at that speed's reference frame,
/// stays open while a speed stays above gate_close_fraction of its gate, and
/// counts once a watched joint has moved min_move_bw from the start pose. A
/// wave is reported as soon as it has wave_swings swings, a handshake once its
/// hand has been held out hold_s, anything else once its pose has been held
/// hold_s; any gesture once the body is back at rest (hands down, trunk
/// upright) after leaving it, or when the movement ends. One report per gesture: a movement that
/// begins with the hand of a reported gesture still up (a wave after a pause) continues it; the next
/// report needs the hands down first. With named models the greeting cues
/// (GreetingCues, on the filtered joints) answer a wave as soon as an arm
/// swings sideways in rhythm and a prayer once the hands are held joined at
/// the chest, whether or not a movement opened; they also overrule the bank's
/// handshake of a swinging arm (a wave) or of joined hands (a prayer); one
/// report per greeting either way. Thesis mode keeps the thesis's per-frame
/// pixel gate on the raw joints and reports when the movement ends.
class GestureStream {
 public:
  explicit GestureStream(const GestureClassifier* classifier);
  /// Returns true and fills `out` (cleared first) with the gestures decided on
  /// this frame: recognised early in a movement, or found in a movement that
  /// just ended (after still_end_s without movement, or cut at max_gesture_s /
  /// max_frames). Frames with a repeated or earlier timestamp are skipped
  /// (counted).
  bool feed(const BodyFrame& frame, std::vector<GestureResult>& out);
  /// Whether the gestures found are answered (the pipeline: the person is
  /// engaged, or the gate is open). While not, the greeting cues follow the
  /// body but take nothing, so a wave begun before the person engaged is
  /// answered once they do.
  void answer_greetings(bool on) { answering_ = on; }
  /// Ends the current movement now (end of a recording).
  bool flush(std::vector<GestureResult>& out);
  void reset();
  bool recording() const { return recording_; }
  long skipped_frames() const { return skipped_; }
  /// Largest number of frames ever buffered (bounded by max_frames).
  int peak_buffered_frames() const { return peak_; }
  /// The frames of the movement in progress as kept (filtered, gaps bridged).
  const std::vector<BodyFrame>& movement() const { return buf_; }
  /// The last frame after filtering (default mode; the raw frame in thesis mode).
  const BodyFrame& last_filtered() const { return cur_; }

 private:
  static constexpr int kRing = 64;  // recent filtered frames (>= kSlowSpanS at 60 FPS)
  static constexpr int kChannels = 5;  // R wrist, R elbow, L wrist, L elbow (rel. shoulder), head height
  static constexpr double kSlowSpanS = 1.0;  // a slow bow opens a movement over this span (s)
  struct Motion {  // the gate's reading of one frame
    double speed[kChannels];  // per channel (bw / s); NaN where unknown
    bool open;                // a movement opens (a speed passed its gate, or a slow bow)
    bool moving;              // a speed is above the gate's closing level
    int first;                // ring index back of the frame a movement opening now begins at
  };
  struct Noise {  // per channel: the pose estimator's noise while nothing moves
    double ms[kChannels] = {0, 0, 0, 0, 0};  // mean square speed ((bw / s)^2)
    bool seen[kChannels] = {false, false, false, false, false};
    double t = 0;  // time of the last frame the estimate saw (s)
  };
  // feed's steps (default mode)
  void follow_body_scale(const BodyFrame& fr);
  void keep_filtered(const BodyFrame& fr);  // fr -> cur_ (filtered), the ring, gaps bridged
  Motion measure_motion();                  // the gate on cur_ (learns the noise outside movements)
  void note_stillness(const Motion& m);     // still_since_, held_since_
  void begin_movement(int first);
  void extend_movement(bool moving);
  void note_pose();  // confirmed_, seen_raised_, was_raised_, was_bent_
  bool end_or_cut(bool found, std::vector<GestureResult>& out);
  bool cues_on() const { return cues_on_; }  // default mode with named models (fixed at construction)
  bool answer_with_cues(double t, std::vector<GestureResult>& out);  // the bank's answers against the cues, then theirs
  // the frames kept
  void bridge(const LandmarkFilter::Bridge& b);  // a gap the filter closed, in the ring and the buffer
  const BodyFrame& ring_at(int back) const;  // 0 = newest
  int ring_reference(double t, double span) const;  // index back of the frame `span` s before t (or the oldest)
  // the gate
  bool channel(const BodyFrame& f, int ch, Vec2& out) const;  // channel vector (px)
  void speeds(double out[kChannels]) const;  // bw / s; NaN where unknown
  double gate(int ch) const;  // the configured opening level (bw / s)
  double noise_floor(int ch) const;  // the opening level the noise allows (bw / s)
  void learn_noise(const double v[kChannels]);
  // the movement's pose
  bool displaced(const BodyFrame& f) const;  // moved min_move_bw from the start pose
  bool bent(const BodyFrame& f) const;  // the trunk bent since the movement's start
  bool arm_raised(const BodyFrame& f, int arm) const;
  bool arm_raised(const BodyFrame& f) const { return arm_raised(f, 0) || arm_raised(f, 1); }
  bool back_at_rest(const BodyFrame& f) const;  // every part raised / bent in this movement seen back at rest
  // reports
  bool reports_early() const;  // early reports on (they need the high-hand rules and no splitting)
  bool try_early(std::vector<GestureResult>& out);
  bool report_early(GestureResult r, std::vector<GestureResult>& out);
  bool finish(std::vector<GestureResult>& out);
  // thesis mode
  bool feed_thesis(const BodyFrame& fr, std::vector<GestureResult>& out);
  bool moved_thesis(const BodyFrame& a, const BodyFrame& b) const;

  const GestureClassifier* clf_;
  std::vector<BodyFrame> buf_;
  std::vector<BodyFrame> ring_;
  int ring_head_ = 0, ring_n_ = 0;
  LandmarkFilter filter_;
  GreetingCues cues_;
  bool cues_on_ = false;
  bool answering_ = true;
  BodyFrame cur_{};
  bool has_prev_ = false;
  BodyFrame prev_{};  // thesis mode: the previous raw frame
  double prev_t_ = 0;
  bool recording_ = false;
  bool confirmed_ = false;  // moved min_move_bw from the start pose
  bool reported_ = false;  // this movement's gesture has been reported
  bool continues_ = false;  // the last movement's reported gesture may go on (a hand still up)
  bool started_raised_ = false;
  bool was_raised_[2] = {false, false};  // per arm: raised since the movement began
  bool was_bent_ = false;  // the trunk bent since the movement began
  bool seen_raised_[2] = {false, false};  // per arm: raised when its wrist was last seen
  BodyFrame start_{};  // the movement's start pose (filtered)
  double last_move_t_ = 0;
  double held_since_[2] = {-1, -1};  // per arm: raised and still since (s), -1 = not
  double still_since_ = -1;  // no watched joint moving since (s), -1 = moving
  double scale_px_ = 0;  // last known shoulder width (px)
  Noise noise_;
  std::vector<GestureResult> scratch_;
  long skipped_ = 0;
  int peak_ = 0;
};

}  // namespace hri_intent
