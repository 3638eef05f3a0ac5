// GestureStream's greeting cues: the bank's answers against the cues, and the
// cues' own answers (GreetingCues, greeting_cues.hpp).
#include <algorithm>
#include <limits>
#include <utility>

#include "hri_intent/gesture_stream.hpp"

namespace hri_intent {

namespace {
GreetingCue cue_of(GestureKind k) {
  switch (k) {
    case GestureKind::WaveRight: return GreetingCue::WaveRight;
    case GestureKind::WaveLeft: return GreetingCue::WaveLeft;
    case GestureKind::Pray: return GreetingCue::Pray;
    default: return GreetingCue::None;
  }
}
GestureKind kind_of_cue(GreetingCue c) {
  switch (c) {
    case GreetingCue::WaveRight: return GestureKind::WaveRight;
    case GreetingCue::WaveLeft: return GestureKind::WaveLeft;
    case GreetingCue::Pray: return GestureKind::Pray;
    default: return GestureKind::Other;
  }
}
}  // namespace

// The bank's answers meet the cues: a handshake of an arm that swings sideways
// is that arm's wave, a handshake with the hands joined at the chest a prayer
// (the bank's commonest confusions on real footage), one while the other hand
// is up in front of the chest no handshake (a two-handed movement: signing,
// talking with the hands), and a greeting the cues already answered is not
// answered again. Then the cues' own answer, if due.
bool GestureStream::answer_with_cues(double t, std::vector<GestureResult>& out) {
  if (!cues_on() || !answering_) return !out.empty();
  auto relabel = [&](GestureResult& r, GreetingCue c) {
    const int m = clf_->model_of(kind_of_cue(c));
    if (m >= 0) r.model = m, r.cue = c;
  };
  size_t kept = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    GestureResult& r = out[i];
    const GestureKind k = clf_->kind_of(r.model);
    if (k == GestureKind::HandshakeRight || k == GestureKind::HandshakeLeft) {
      const int arm = k == GestureKind::HandshakeRight ? 0 : 1;
      if (cues_.swinging(arm)) relabel(r, arm == 0 ? GreetingCue::WaveRight : GreetingCue::WaveLeft);
      else if (cues_.joined()) relabel(r, GreetingCue::Pray);
      else if (cues_.other_hand_up(arm, r.start_s, r.end_s)) continue;
    }
    const GreetingCue c = cue_of(clf_->kind_of(r.model));
    if (c != GreetingCue::None) {
      if (cues_.reported(c)) continue;
      cues_.mark_reported(c);
    }
    if (kept != i) out[kept] = std::move(r);  // (a self-move would empty the result's vectors)
    ++kept;
  }
  out.resize(kept);
  const GreetingCue due = cues_.take(t);
  const int model = clf_->model_of(kind_of_cue(due));
  if (due != GreetingCue::None && model >= 0) {
    GestureResult r;
    r.model = model;
    r.cue = due;
    // from where the movement under way began (the raise before the swings), else the cue's own start
    r.start_s = recording_ && !buf_.empty() ? std::min(buf_.front().t, cues_.start_of(due)) : cues_.start_of(due);
    r.end_s = t;
    r.margin = std::numeric_limits<double>::infinity();
    out.push_back(std::move(r));
    if (recording_) reported_ = true;  // the movement under way is this greeting: answered
  }
  return !out.empty();
}

}  // namespace hri_intent
