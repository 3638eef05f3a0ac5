// The dynamic gesture detector (thesis Sec. 3.4): gated motion, segmentation
// by acceleration extrema, segment angles, segment labels, HMM bank, and a
// per-person streaming detector.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "hri_intent/classifiers.hpp"
#include "hri_intent/hmm.hpp"
#include "hri_intent/segment_angles.hpp"
#include "hri_intent/signal.hpp"

namespace hri_intent {

struct GestureConfig {
  /// true: the thesis's pixel gates per frame and a 0.1 s frame period
  /// (reproduces the 10 FPS / 640x480 behaviour); false: speeds in body
  /// widths (shoulder width) per second from the frames' timestamps, so the
  /// detector does not depend on image size, distance or frame rate.
  bool thesis_compatible = false;
  double gate_px = 30.0;             ///< thesis: per-frame move that counts (px)
  double trunk_gate_px = 20.0;       ///< thesis: same for the trunk reference joint (px)
  double thesis_dt_s = 0.1;          ///< thesis: frame period (s)
  double gate_bw_per_s = 1.5;        ///< default: joint speed that counts (shoulder widths / s)
  double trunk_gate_bw_per_s = 1.0;  ///< default: same for the trunk (neck, nose)
  double still_end_s = 2.0;          ///< a gesture ends after this long without gated movement (s)
  /// ... or after this long while an arm is still raised (a wave pausing, a
  /// hand held out for a handshake); <= still_end_s means the same rule.
  double still_end_raised_s = 2.0;
  /// A movement that starts with an arm already raised and ends with both arms
  /// down is the end of an earlier gesture (lowering a held hand), not a new one.
  bool ignore_lowering = false;
  double max_gesture_s = 15.0;       ///< longer movements are cut and classified (bounded memory)
  int max_frames = 1024;             ///< hard bound on buffered frames per person
  Window window = Window::Bartlett;  ///< smoothing window (thesis choice)
  double window_s = 0.5;             ///< smoothing window length (s); thesis mode: window_frames
  int window_frames = 5;
  double min_segment_bw = 0.2;       ///< a segment must move its joint at least this far (shoulder widths)
  AngleConvention angles = AngleConvention::Published;
  double reject_margin = 0.0;        ///< best minus second log-likelihood below this -> no gesture
  double min_loglik_per_symbol = -12.0;  ///< mean log-likelihood per symbol below this -> no gesture
  /// One movement may hold several gestures (bows in a row): its label
  /// sequence is split where that raises the summed log-likelihood by more
  /// than this per extra gesture (nats); +inf keeps one gesture per movement.
  double split_penalty = std::numeric_limits<double>::infinity();
  /// A handshake whose hand rose more than this far above its shoulder
  /// (shoulder widths, second-highest frame) is that arm's wave: a wave done
  /// fast swings during the raise and segments like a handshake (the confusion
  /// thesis Fig. 5.11 reports). +inf disables (thesis mode).
  double wave_hand_above_shoulder_bw = std::numeric_limits<double>::infinity();
};

/// Relabel rule for wave_hand_above_shoulder_bw: model `from` becomes model
/// `to` when the wrist of `arm` (0 right, 1 left) rose high.
struct HighHandRule {
  int from, to, arm;
};

/// One frame of one person: time (s) and 25 BODY_25 joints (x_px, y_px, c).
struct BodyFrame {
  double t;
  double joints[75];
};

struct GestureSegment {
  int begin, end;    ///< frame indices within the gesture
  unsigned parts;    ///< SegmentPart bits
  double angles[5];  ///< theta1, theta2, phi1, phi2, lambda (deg)
  int label;         ///< segment label (Table 5.1)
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
  GestureClassifier(Classifier segment_classifier, std::vector<DiscreteHmm> models, int no_gesture_index,
                    int end_symbol, GestureConfig config, std::vector<HighHandRule> high_hand_rules = {});

  const GestureConfig& config() const { return cfg_; }
  int n_models() const { return static_cast<int>(models_.size()); }

  /// The segments of a finished gesture (frames in time order).
  std::vector<GestureSegment> segment(const std::vector<BodyFrame>& frames) const;
  /// Segments -> labels -> HMM bank -> decision (one gesture per movement).
  GestureResult classify(const std::vector<BodyFrame>& frames) const;
  /// The same, with the movement's label sequence split into consecutive
  /// gestures by dynamic programming over the bank (split_penalty); only
  /// recognised gestures are returned, in time order.
  std::vector<GestureResult> classify_all(const std::vector<BodyFrame>& frames) const;
  /// The bank alone on a label sequence. With an end symbol, immediate
  /// repeats are collapsed (a raise split by a dip in speed is one raise) and
  /// the end symbol is appended, as the models were trained.
  GestureResult classify_labels(const std::vector<int>& labels) const;

 private:
  void apply_high_hand_rules(GestureResult& r, const std::vector<BodyFrame>& frames, int first, int last) const;
  Classifier seg_;
  std::vector<DiscreteHmm> models_;
  HmmBank bank_;  // models_ laid out for scoring all at once
  int none_;
  int end_symbol_;
  GestureConfig cfg_;
  std::vector<HighHandRule> rules_;
};

/// Per-person streaming detector: feed one frame at a time.
class GestureStream {
 public:
  explicit GestureStream(const GestureClassifier* classifier);
  /// Returns true and fills `out` (cleared first) with the gestures of a
  /// movement that just ended (after still_end_s without movement, or cut at
  /// max_gesture_s / max_frames). Frames with a repeated or earlier timestamp
  /// are skipped (counted).
  bool feed(const BodyFrame& frame, std::vector<GestureResult>& out);
  /// Ends the current movement now (end of a recording).
  bool flush(std::vector<GestureResult>& out);
  void reset();
  bool recording() const { return recording_; }
  long skipped_frames() const { return skipped_; }
  /// Largest number of frames ever buffered (bounded by max_frames).
  int peak_buffered_frames() const { return peak_; }

 private:
  bool moved(const BodyFrame& a, const BodyFrame& b) const;
  bool arm_raised(const BodyFrame& f) const;
  bool finish(std::vector<GestureResult>& out);
  const GestureClassifier* clf_;
  std::vector<BodyFrame> buf_;
  bool has_prev_ = false;
  BodyFrame prev_{};
  bool recording_ = false;
  bool started_raised_ = false;
  double last_move_t_ = 0;
  double scale_px_ = 0;  // last known shoulder width (px)
  long skipped_ = 0;
  int peak_ = 0;
};

/// Shoulder width (px, Euclidean) of one frame; NaN if a shoulder is missing.
double body_scale_px(const double* joints);

}  // namespace hri_intent
