// The gesture classifier (thesis Sec. 3.4): segmentation of a movement by
// acceleration extrema, segment angles, segment labels, the HMM bank's
// decision, and the kinematic rules on it (hand height, gesture structure).
#pragma once

#include <string>
#include <vector>

#include "hri_intent/body_frame.hpp"
#include "hri_intent/classifiers.hpp"
#include "hri_intent/gesture_config.hpp"
#include "hri_intent/greeting_cues.hpp"
#include "hri_intent/hmm.hpp"
#include "hri_intent/segment_angles.hpp"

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
  /// The greeting cue that decided the gesture (GestureStream): a wave's swing
  /// or joined hands, whether the bank said otherwise or nothing; None: the bank.
  GreetingCue cue = GreetingCue::None;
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
  /// The gesture kind of model m (Other when the models were not named or m is out of range).
  GestureKind kind_of(int m) const;
  /// The first model of a gesture kind, or -1.
  int model_of(GestureKind k) const;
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

}  // namespace hri_intent
