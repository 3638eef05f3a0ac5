// The streaming pipeline (potential intent -> engagement -> gestures) and
// engagement alone.
#include "common.hpp"
#include "hri_intent/pipeline.hpp"
#include "people_arrays.hpp"

namespace hri_intent::bind {

namespace {

py::list events_list(const std::vector<PipelineEvent>& evs) {
  static const char* kType[] = {"person_appeared", "person_left", "intent_changed", "gesture"};
  py::list out;
  for (const auto& e : evs) {
    py::dict d;
    d["type"] = kType[e.type];
    d["t"] = e.t;
    d["person"] = e.person;
    if (e.type == PipelineEvent::kIntentChanged) {
      d["intent"] = e.intent;
      d["score"] = e.score;
      d["state"] = static_cast<Engagement::State>(e.state);
    } else if (e.type == PipelineEvent::kGesture) {
      d["gesture"] = gesture_result_dict(e.gesture);
    }
    out.append(d);
  }
  return out;
}

using IArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

}  // namespace

void bind_pipeline(py::module_& m) {
  py::class_<Engagement>(m, "Engagement", "Engagement hysteresis (evidence level in [0, 1], seconds)")
      .def(py::init<>())
      .def(
          "update",
          [](Engagement& e, const EngagementParams& params, double t, bool pi) {
            params.validate();
            return e.update(params, t, pi);
          },
          py::arg("params"), py::arg("t"), py::arg("potential_intent"),
          "Advance to t (s); True when `engaged` changed.")
      .def("restart", &Engagement::restart, "The evidence of a person not yet engaged starts again from 0.")
      .def_readonly("level", &Engagement::level)
      .def_readonly("engaged", &Engagement::engaged)
      .def_readonly("state", &Engagement::state);

  py::class_<Pipeline>(m, "Pipeline", "Per-person potential intent, engagement and gestures over frames")
      .def(py::init<const IntentModel*, const GestureClassifier*, PipelineConfig>(), py::arg("intent_model"),
           py::arg("gesture_classifier"), py::arg("config") = PipelineConfig{}, py::keep_alive<1, 2>(),
           py::keep_alive<1, 3>())
      .def(
          "step",
          [](Pipeline& p, double t, const IArray& ids, const PeopleBatch& people) {
            require(ids.ndim() == 1 && ids.shape(0) == people.n,
                    "ids: expected shape (n,), one per person of the batch");
            const py::ssize_t n = people.n;
            std::vector<PersonInput> in(n);
            for (py::ssize_t i = 0; i < n; ++i) {
              PersonInput& q = in[i];
              q.id = ids.data()[i];
              q.has_face = people.has_face(i);
              q.face = people.face(i);
              q.has_body = people.has_body(i);
              q.joints = people.joints_of(i);
            }
            std::vector<IntentScores> scores;
            std::vector<PipelineEvent> evs;
            {
              py::gil_scoped_release release;
              p.step(t, in.data(), static_cast<int>(n), scores, evs);
            }
            ScoreArrays out(n);
            for (py::ssize_t i = 0; i < n; ++i) out.set(i, scores[i]);
            return py::make_tuple(out.to_dict(), events_list(evs));
          },
          py::arg("t"), py::arg("ids"), py::arg("people"), "One frame: (scores dict of arrays, events list).")
      .def(
          "replay",
          [](Pipeline& p, const DArray& t, const IArray& ids, const DArray& joints, bool finish) {
            // Landmark recordings (no face): F frames, up to P people each (id -1 = nobody).
            require(t.ndim() == 1, "t: expected shape (F,)");
            const py::ssize_t F = t.shape(0);
            require(ids.ndim() == 2 && ids.shape(0) == F, "ids: expected shape (F, P)");
            const py::ssize_t P = ids.shape(1);
            require(joints.ndim() == 4 && joints.shape(0) == F && joints.shape(1) == P && joints.shape(2) == 25 &&
                        joints.shape(3) == 3,
                    "joints: expected shape (F, P, 25, 3)");
            std::vector<PipelineEvent> evs;
            {
              py::gil_scoped_release release;
              std::vector<PersonInput> in(P);
              std::vector<IntentScores> scores;
              for (py::ssize_t f = 0; f < F; ++f) {
                int n = 0;
                for (py::ssize_t k = 0; k < P; ++k) {
                  const int id = ids.data()[f * P + k];
                  if (id < 0) continue;
                  PersonInput& q = in[n++];
                  q.id = id;
                  q.has_face = false;
                  q.has_body = true;
                  q.joints = joints.data() + (f * P + k) * 75;
                }
                p.step(t.data()[f], in.data(), n, scores, evs);
              }
              if (finish) p.finish(evs);
            }
            return events_list(evs);
          },
          py::arg("t"), py::arg("ids"), py::arg("joints"), py::arg("finish") = true,
          "Landmark frames (no faces) through the pipeline; events. finish=False keeps the movements in progress "
          "(feed a long stream in chunks).")
      .def("finish",
           [](Pipeline& p) {
             std::vector<PipelineEvent> evs;
             p.finish(evs);
             return events_list(evs);
           })
      .def(
          "leave",
          [](Pipeline& p, double t, const IArray& ids) {
            require(ids.ndim() == 1, "ids: expected shape (n,)");
            std::vector<PipelineEvent> evs;
            for (py::ssize_t i = 0; i < ids.shape(0); ++i) p.leave(t, ids.data()[i], evs);
            return events_list(evs);
          },
          py::arg("t"), py::arg("ids"),
          "These people have left at t (s), whatever person_unseen_s says (a scene cut): person_left events; "
          "ids not active are ignored.")
      .def(
          "engagement",
          [](const Pipeline& p, int id) -> py::object {
            const Engagement* e = p.engagement(id);
            if (e == nullptr) return py::none();
            return py::make_tuple(e->engaged, e->state, e->level);
          },
          py::arg("person"), "(engaged, state, level) of an active person, or None")
      .def_property_readonly("n_active", &Pipeline::n_active)
      .def_property_readonly("skipped_frames", &Pipeline::skipped_frames);
}

}  // namespace hri_intent::bind
