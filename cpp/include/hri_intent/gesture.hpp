// The dynamic gesture detector (thesis Sec. 3.4): gated motion, segmentation
// by acceleration extrema, segment angles, segment labels, HMM bank, and a
// per-person streaming detector.
#pragma once

#include <string>
#include <vector>

#include "hri_intent/body_frame.hpp"
#include "hri_intent/classifiers.hpp"
#include "hri_intent/gesture_config.hpp"
#include "hri_intent/hmm.hpp"
#include "hri_intent/landmark_filter.hpp"
#include "hri_intent/segment_angles.hpp"
#include "hri_intent/signal.hpp"

namespace hri_intent {

/// Relabel rule for wave_hand_above_shoulder_bw: model `from` becomes model
/// `to` when the wrist of `arm` (0 right, 1 left) rose high.
struct HighHandRule {
  int from, to, arm;
};

/// What a model's gesture looks like, for the structure checks of the
/// default mode (GestureClassifier, from the models' names).
enum class GestureKind { Other, HandshakeRight, HandshakeLeft, WaveRight, WaveLeft, Bow, Pray };

/// The kind of a gesture name ("handshake_right", ..., "bow", "pray"); Other for any other name.
GestureKind gesture_kind(const std::string& name);

/// Label of a segment whose joints were missing in too many of its frames:
/// not given to the HMMs (a segment of unknown kind, not "lower an arm").
constexpr int kUnknownSegment = -1;

struct GestureSegment {
  int begin, end;    ///< frame indices within the gesture
  unsigned parts;    ///< SegmentPart bits
  double angles[5];  ///< theta1, theta2, phi1, phi2, lambda (deg), from the segment's first and last valid frames
  int label;         ///< segment label (Table 5.1), or kUnknownSegment
};

struct GestureResult {
  int model = -1;                 ///< index of the winning model, -1 = no gesture
  double start_s = 0, end_s = 0;
  std::vector<double> log_likelihoods;  ///< per model
  std::vector<GestureSegment> segments;
  double margin = 0;              ///< best minus second log-likelihood
  int hmm_model = -1;             ///< the bank's own winner (differs from model after a HighHandRule)
};

/// Segment classifier + HMM bank: classifies one finished gesture.
class GestureClassifier {
 public:
  /// @param models one HMM per gesture, then the no-gesture model at `no_gesture_index`
  /// @param end_symbol symbol appended to every sequence (-1: none, as the thesis)
  /// @param model_names the models' gesture names (gesture_kind); with them the default mode checks each
  ///        decision against the gesture's structure (check_structure); empty: no checks
  /// @param collapse_repeats immediate label repeats are one symbol (as the models were trained)
  GestureClassifier(Classifier segment_classifier, std::vector<DiscreteHmm> models, int no_gesture_index,
                    int end_symbol, GestureConfig config, std::vector<HighHandRule> high_hand_rules = {},
                    const std::vector<std::string>& model_names = {}, bool collapse_repeats = true);

  const GestureConfig& config() const { return cfg_; }
  int n_models() const { return bank_.n_models(); }

  /// The segments of a finished gesture (frames in time order). With
  /// `complete_only` (a movement still going on), segments that end where the
  /// smoothing window still reaches past the last frame are left out.
  std::vector<GestureSegment> segment(const std::vector<BodyFrame>& frames, bool complete_only = false) const;
  /// Segments -> labels -> HMM bank -> decision (one gesture per movement).
  GestureResult classify(const std::vector<BodyFrame>& frames) const;
  /// A movement still going on, decided on its complete segments as if it
  /// ended now (used by GestureStream for early reports).
  GestureResult classify_so_far(const std::vector<BodyFrame>& frames) const;
  /// The same, with the movement's label sequence split into consecutive
  /// gestures by dynamic programming over the bank (split_penalty); only
  /// recognised gestures are returned, in time order.
  std::vector<GestureResult> classify_all(const std::vector<BodyFrame>& frames) const;
  /// The bank alone on a label sequence. Immediate repeats are collapsed
  /// when the models were trained so (a raise split by a dip in speed is one
  /// raise) and the end symbol is appended if there is one. Unknown
  /// segments (kUnknownSegment) are skipped.
  GestureResult classify_labels(const std::vector<int>& labels) const;

  const std::vector<HighHandRule>& high_hand_rules() const { return rules_; }

 private:
  GestureResult decide(std::vector<GestureSegment> segs, const std::vector<BodyFrame>& frames) const;
  /// The bank's winner for frames [first, last] against their kinematics:
  /// the hand-height rules, then the structure checks.
  void apply_kinematic_rules(GestureResult& r, const std::vector<BodyFrame>& frames, int first, int last) const {
    apply_high_hand_rules(r, frames, first, last);
    check_structure(r, frames, first, last);
  }
  void apply_high_hand_rules(GestureResult& r, const std::vector<BodyFrame>& frames, int first, int last) const;
  /// Default mode: the winner is dropped (model -1) when frames [first, last]
  /// lack its gesture's structure: a wave's or handshake's hand at the face,
  /// a handshake's arm stretched sideways, a prayer's wrists crossed, a bow or
  /// prayer of a body that turned or came closer, a bow whose neck rose or
  /// fell by more than the bow moves it (sitting down, standing up).
  void check_structure(GestureResult& r, const std::vector<BodyFrame>& frames, int first, int last) const;
  Classifier seg_;
  HmmBank bank_;  // the gesture HMMs, laid out for scoring all at once
  int none_;
  int end_symbol_;
  GestureConfig cfg_;
  std::vector<HighHandRule> rules_;
  std::vector<GestureKind> kinds_;  // per model; empty: no structure checks
  bool collapse_;
};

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
/// report needs the hands down first. Thesis mode keeps the thesis's per-frame pixel gate on
/// the raw joints and reports when the movement ends.
class GestureStream {
 public:
  explicit GestureStream(const GestureClassifier* classifier);
  /// Returns true and fills `out` (cleared first) with the gestures decided on
  /// this frame: recognised early in a movement, or found in a movement that
  /// just ended (after still_end_s without movement, or cut at max_gesture_s /
  /// max_frames). Frames with a repeated or earlier timestamp are skipped
  /// (counted).
  bool feed(const BodyFrame& frame, std::vector<GestureResult>& out);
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
  bool feed_thesis(const BodyFrame& fr, std::vector<GestureResult>& out);
  bool moved_thesis(const BodyFrame& a, const BodyFrame& b) const;
  void bridge(const LandmarkFilter::Bridge& b);  // a gap the filter closed, in the ring and the buffer
  const BodyFrame& ring_at(int back) const;   // 0 = newest
  int ring_reference(double t, double span) const;  // index back of the frame `span` s before t (or the oldest)
  static constexpr double kSlowSpanS = 1.0;  // a slow bow opens a movement over this span (s)
  bool channel(const BodyFrame& f, int ch, Vec2& out) const;  // channel vector (px)
  void speeds(double out[kChannels]) const;   // bw / s; NaN where unknown
  bool displaced(const BodyFrame& f) const;    // moved min_move_bw from the start pose
  bool bent(const BodyFrame& f) const;  // the trunk bent since the movement's start
  bool arm_raised(const BodyFrame& f, int arm) const;
  bool arm_raised(const BodyFrame& f) const { return arm_raised(f, 0) || arm_raised(f, 1); }
  bool back_at_rest(const BodyFrame& f) const;  // every part raised / bent in this movement seen back at rest
  bool reports_early() const;  // early reports on (they need the high-hand rules and no splitting)
  bool try_early(std::vector<GestureResult>& out);
  bool report_early(GestureResult r, std::vector<GestureResult>& out);
  bool finish(std::vector<GestureResult>& out);
  const GestureClassifier* clf_;
  std::vector<BodyFrame> buf_;
  std::vector<BodyFrame> ring_;
  int ring_head_ = 0, ring_n_ = 0;
  LandmarkFilter filter_;
  BodyFrame cur_{};
  bool has_prev_ = false;
  BodyFrame prev_{};       // thesis mode: the previous raw frame
  double prev_t_ = 0;
  bool recording_ = false;
  bool confirmed_ = false;  // moved min_move_bw from the start pose
  bool reported_ = false;   // this movement's gesture has been reported
  bool continues_ = false;  // the last movement's reported gesture may go on (a hand still up)
  bool started_raised_ = false;
  bool was_raised_[2] = {false, false};  // per arm: raised since the movement began
  bool was_bent_ = false;                // the trunk bent since the movement began
  bool seen_raised_[2] = {false, false};  // per arm: raised when its wrist was last seen
  BodyFrame start_{};       // the movement's start pose (filtered)
  double last_move_t_ = 0;
  double held_since_[2] = {-1, -1};  // per arm: raised and still since (s), -1 = not
  double still_since_ = -1;          // no watched joint moving since (s), -1 = moving
  double scale_px_ = 0;  // last known shoulder width (px)
  double noise_ms_[kChannels] = {0, 0, 0, 0, 0};  // per channel: mean square speed without movement ((bw / s)^2)
  bool noise_seen_[kChannels] = {false, false, false, false, false};
  double noise_t_ = 0;   // time of the last frame the noise estimate saw (s)
  std::vector<GestureResult> scratch_;
  long skipped_ = 0;
  int peak_ = 0;
};

}  // namespace hri_intent
