// The per-person streaming pipeline of the live system (thesis Ch. 4):
// potential intent -> engagement (hysteresis in seconds) -> gestures reported
// while engaged (movements are followed for everyone in view), for every
// person of every frame, with bounded state and no heap allocation per frame
// of a still person once warmed up (the gesture buffers are reserved per
// slot; classifying a movement, while it goes on and when it ends, allocates).
// Person ids come from the caller's tracker.
#pragma once

#include <vector>

#include "hri_intent/gesture_stream.hpp"
#include "hri_intent/intent.hpp"

namespace hri_intent {

struct EngagementParams {
  double engage_after_s = 1.0;     ///< potential intent held this long -> engaged (s)
  double disengage_after_s = 1.5;  ///< its absence held this long -> disengaged (s)
  double max_gap_s = 0.5;          ///< a longer gap between frames counts this much (s)

  /// @throws InvalidArgument unless every time is a positive number of seconds (< 1e6).
  void validate() const;
};

/// Engagement as an evidence level in [0, 1]: +dt/engage_after_s on a frame
/// with potential intent, -dt/disengage_after_s without; engaged at 1,
/// disengaged at 0 (between: engaging / disengaging).
struct Engagement {
  enum State : int { kUnknown = 0, kDisengaged = 1, kEngaging = 2, kEngaged = 3, kDisengaging = 4 };
  double level = 0.0;
  bool engaged = false;
  State state = kUnknown;
  double last_t = 0.0;
  bool started = false;
  /// Advance to t (s); returns true when `engaged` changed.
  bool update(const EngagementParams& p, double t, bool potential_intent);
  /// The evidence of a person not yet engaged starts again from 0 (an engaged one keeps its hysteresis).
  void restart();
};

struct PipelineConfig {
  EngagementParams engagement;
  bool gate_open = false;      ///< analyse gestures whatever the intent
  double person_unseen_s = 1.0;  ///< a person not seen for this long has left (s)
  int max_people = 16;         ///< people per frame beyond this are ignored
  /// A frame without a face restarts the engagement of a person not yet engaged (Engagement::restart):
  /// the second of looking that engages must be one unbroken look. For sources that look for faces.
  bool restart_without_face = false;

  /// @throws InvalidArgument on bad engagement times, person_unseen_s <= 0 or max_people outside 1..256.
  void validate() const;
};

/// One person in one frame, as the pipeline reads it.
struct PersonInput {
  int id = -1;                 ///< tracker id (>= 0)
  bool has_face = false;
  FaceObservation face;
  bool has_body = false;
  const double* joints = nullptr;  ///< 25 x 3 BODY_25 (x_px, y_px, c), row-major
};

struct PipelineEvent {
  enum Type : int { kAppeared = 0, kLeft = 1, kIntentChanged = 2, kGesture = 3 };
  PipelineEvent(Type ty, double time_s, int id) : type(ty), t(time_s), person(id) {}
  Type type;
  double t;
  int person;
  bool intent = false;              ///< kIntentChanged
  double score = 0.0;               ///< kIntentChanged: fused score
  int state = 0;                    ///< kIntentChanged: Engagement::State
  GestureResult gesture;            ///< kGesture
};

class Pipeline {
 public:
  Pipeline(const IntentModel* intent, const GestureClassifier* gestures, PipelineConfig config);

  /// One frame at time t (s, increasing; others are skipped and counted).
  /// Fills `scores` (one per input person, in order) and appends events to `out`.
  void step(double t, const PersonInput* people, int n, std::vector<IntentScores>& scores,
            std::vector<PipelineEvent>& out);
  /// End of the source: classify the movements in progress of engaged people.
  void finish(std::vector<PipelineEvent>& out);
  /// The person has left at t (s) whatever person_unseen_s says (a scene cut):
  /// appends person_left and drops the movement in progress; returns false for
  /// an id that is not active.
  bool leave(double t, int id, std::vector<PipelineEvent>& out);

  int n_active() const;
  long skipped_frames() const { return skipped_; }
  const PipelineConfig& config() const { return cfg_; }
  /// The engagement of an active person (nullptr if unknown).
  const Engagement* engagement(int id) const;

 private:
  struct Slot {
    int id = -1;
    bool active = false;
    double first_t = 0, last_t = 0;
    Engagement engagement;
    GestureStream stream;
    explicit Slot(const GestureClassifier* g) : stream(g) {}
  };
  Slot* find(int id);
  Slot* acquire(int id);
  void emit_found_gestures(double t, int person, std::vector<PipelineEvent>& out);  // found_ -> events
  const IntentModel* intent_;
  const GestureClassifier* gestures_;
  PipelineConfig cfg_;
  std::vector<Slot> slots_;
  std::vector<GestureResult> found_;  // scratch
  double t_ = 0;
  bool started_ = false;
  long skipped_ = 0;
};

}  // namespace hri_intent
