#include "hri_intent/pipeline.hpp"

#include <algorithm>
#include <cmath>

namespace hri_intent {

bool Engagement::update(const EngagementParams& p, double t, bool potential_intent) {
  const double dt = started ? std::min(std::max(t - last_t, 0.0), p.max_gap_s) : 0.0;
  last_t = started ? std::max(t, last_t) : t;
  started = true;
  level =
      potential_intent ? std::min(1.0, level + dt / p.engage_after_s) : std::max(0.0, level - dt / p.disengage_after_s);
  const bool was = engaged;
  if (level >= 1.0) engaged = true;
  else if (level <= 0.0) engaged = false;
  if (engaged) state = (potential_intent || level >= 1.0) ? kEngaged : kDisengaging;
  else state = potential_intent ? kEngaging : kDisengaged;
  return engaged != was;
}

void Engagement::restart() {
  if (!engaged) level = 0.0;
}

void EngagementParams::validate() const {
  for (double v : {engage_after_s, disengage_after_s, max_gap_s})
    if (!(v > 0) || !(v < 1e6)) throw InvalidArgument("engagement times must be positive seconds");
}

void PipelineConfig::validate() const {
  engagement.validate();
  if (!(person_unseen_s > 0) || max_people < 1 || max_people > 256)
    throw InvalidArgument("person_unseen_s must be > 0 and max_people in 1..256");
}

Pipeline::Pipeline(const IntentModel* intent, const GestureClassifier* gestures, PipelineConfig cfg)
    : intent_(intent), gestures_(gestures), cfg_(cfg) {
  if (intent_ == nullptr || gestures_ == nullptr)
    throw InvalidArgument("Pipeline needs an intent model and a gesture classifier");
  cfg_.validate();
  // Slots are made once (twice max_people: people leaving while others arrive)
  // and reused: no allocation per frame.
  slots_.reserve(2 * static_cast<size_t>(cfg_.max_people));
  for (int i = 0; i < 2 * cfg_.max_people; ++i) slots_.emplace_back(gestures_);
}

Pipeline::Slot* Pipeline::find(int id) {
  for (auto& s : slots_)
    if (s.active && s.id == id) return &s;
  return nullptr;
}

const Engagement* Pipeline::engagement(int id) const {
  for (const auto& s : slots_)
    if (s.active && s.id == id) return &s.engagement;
  return nullptr;
}

Pipeline::Slot* Pipeline::acquire(int id) {
  for (auto& s : slots_)
    if (!s.active) {
      s.id = id;
      s.active = true;
      s.engagement = Engagement{};
      s.stream.reset();
      return &s;
    }
  return nullptr;  // more people than slots: ignored this frame
}

int Pipeline::n_active() const {
  int n = 0;
  for (const auto& s : slots_) n += s.active;
  return n;
}

void Pipeline::step(double t, const PersonInput* people, int n, std::vector<IntentScores>& scores,
                    std::vector<PipelineEvent>& out) {
  scores.assign(static_cast<size_t>(std::max(n, 0)), IntentScores{});
  if (!std::isfinite(t) || (started_ && !(t > t_))) {
    ++skipped_;
    return;
  }
  started_ = true;
  t_ = t;
  // People not seen for person_unseen_s have left (their movement is dropped).
  for (auto& s : slots_)
    if (s.active && t - s.last_t > cfg_.person_unseen_s) {
      PipelineEvent e{PipelineEvent::kLeft, t, s.id};
      out.push_back(std::move(e));
      s.active = false;
      s.stream.reset();
    }
  const int m = std::min(n, cfg_.max_people);
  for (int k = 0; k < m; ++k) {
    const PersonInput& p = people[k];
    if (p.id < 0) continue;
    Slot* s = find(p.id);
    if (s == nullptr) {
      s = acquire(p.id);
      if (s == nullptr) continue;
      s->first_t = t;
      out.push_back(PipelineEvent{PipelineEvent::kAppeared, t, p.id});
    }
    s->last_t = t;
    const PersonFeatures f =
        extract_features(*intent_, p.has_face ? &p.face : nullptr, p.has_body ? p.joints : nullptr);
    const IntentScores sc = score_features(*intent_, f);
    scores[k] = sc;
    if (cfg_.restart_without_face && !p.has_face) s->engagement.restart();
    if (s->engagement.update(cfg_.engagement, t, sc.potential_intent) && !cfg_.gate_open) {
      PipelineEvent e{PipelineEvent::kIntentChanged, t, p.id};
      e.intent = s->engagement.engaged;
      e.score = sc.fused;
      e.state = s->engagement.state;
      out.push_back(std::move(e));
    }
    // Movements are followed whatever the gate (one begun before the person
    // engaged counts from where it began); gestures are reported only through it.
    if (p.has_body) {
      BodyFrame fr;
      fr.t = t;
      std::copy(p.joints, p.joints + 75, fr.joints);
      const bool answered = cfg_.gate_open || s->engagement.engaged;
      s->stream.answer_greetings(answered);
      if (s->stream.feed(fr, found_) && answered) emit_found_gestures(t, p.id, out);
    }
  }
}

bool Pipeline::leave(double t, int id, std::vector<PipelineEvent>& out) {
  Slot* s = find(id);
  if (s == nullptr) return false;
  out.push_back(PipelineEvent{PipelineEvent::kLeft, t, id});
  s->active = false;
  s->stream.reset();
  return true;
}

void Pipeline::finish(std::vector<PipelineEvent>& out) {
  for (auto& s : slots_)
    if (s.active && (cfg_.gate_open || s.engagement.engaged) && s.stream.flush(found_))
      emit_found_gestures(t_, s.id, out);
}

void Pipeline::emit_found_gestures(double t, int person, std::vector<PipelineEvent>& out) {
  for (auto& g : found_) {
    PipelineEvent e{PipelineEvent::kGesture, t, person};
    e.gesture = std::move(g);
    out.push_back(std::move(e));
  }
}

}  // namespace hri_intent
