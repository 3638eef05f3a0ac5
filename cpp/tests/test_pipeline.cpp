// The streaming pipeline allocates nothing per frame.
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "harness.hpp"
#include "hri_intent/classifiers.hpp"
#include "hri_intent/hmm.hpp"
#include "hri_intent/intent.hpp"
#include "hri_intent/pipeline.hpp"

using namespace hri_intent;

// Counting allocator: every heap allocation of the process goes through here
// (all the replaceable forms, so that none pairs with another allocator's).
static long g_allocs = 0;
static void* counted_alloc(std::size_t n) {
  ++g_allocs;
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

// The streaming pipeline allocates nothing per frame once warmed up: not
// for a person standing, nor while a movement is being buffered. (Classifying
// a finished movement builds its result, which allocates, once per gesture.)
static void test_pipeline_no_heap_allocation_per_frame() {
  RowMatrixXd H(4, 3);
  H << 0, 0, 0, 0.1, 0, 0, 1, 1, 1, 1.1, 1, 1;
  RowMatrixXd P(4, 1);
  P << 50, 60, 150, 170;
  IntentModel im{KnnClassifier(H, {1, 1, 0, 0}, 1), HeadRepresentation::ThesisEuler, Alignment::Published,
                 KnnClassifier(P, {0, 0, 1, 1}, 1)};
  im.validate();
  RowMatrixXd S(11, 5);
  std::vector<int> labels;
  for (int i = 0; i < 11; ++i) {
    S.row(i) << 10.0 * i, -5.0 * i, 3.0 * i, 0, i % 2;
    labels.push_back(i);
  }
  RowMatrixXd T(2, 2), E(2, 12);
  T << 0.9, 0.1, 0.1, 0.9;
  E.setConstant(1.0 / 12);
  std::vector<DiscreteHmm> hmms(2, DiscreteHmm({0.5, 0.5}, T, E));
  GestureConfig gc;
  GestureClassifier clf(KnnClassifier(S, labels, 1), hmms, 1, 11, gc);
  PipelineConfig pc;
  pc.gate_open = true;
  Pipeline pipe(&im, &clf, pc);
  std::vector<double> j(75, 0.0);
  auto set = [&](int k, double x, double y) { j[3 * k] = x, j[3 * k + 1] = y, j[3 * k + 2] = 0.9; };
  set(0, 320, 140), set(1, 320, 200), set(2, 250, 200), set(5, 390, 200), set(8, 320, 350);
  set(3, 240, 270), set(4, 240, 330), set(6, 400, 270), set(7, 400, 330);
  PersonInput person;
  person.id = 7;
  person.has_body = true;
  person.joints = j.data();
  std::vector<IntentScores> scores;
  std::vector<PipelineEvent> events;
  events.reserve(16);
  double t = 0;
  for (int f = 0; f < 60; ++f, t += 1.0 / 30) pipe.step(t, &person, 1, scores, events);  // warm up
  CHECK(events.size() == 1 && events[0].type == PipelineEvent::kAppeared);
  long before = g_allocs;
  for (int f = 0; f < 300; ++f, t += 1.0 / 30) pipe.step(t, &person, 1, scores, events);  // standing still
  CHECK(g_allocs == before);
  before = g_allocs;
  for (int f = 0; f < 60; ++f, t += 1.0 / 30) {  // waving: the stream buffers the movement
    set(4, 240 + 60 * std::sin(f * 0.5), 150 + 20 * std::cos(f * 0.5));
    pipe.step(t, &person, 1, scores, events);
  }
  CHECK(g_allocs == before);
  CHECK(pipe.n_active() == 1);
  set(4, 240, 330);
  for (int f = 0; f < 90; ++f, t += 1.0 / 30) pipe.step(t, &person, 1, scores, events);  // still: the movement ends
  bool classified = false;
  for (const auto& e : events) classified = classified || e.type == PipelineEvent::kGesture;
  CHECK(classified);  // the waving frames above were really buffered as one movement
  CHECK(g_allocs > before);  // ... and its classification allocated (once per gesture, not per frame)
  // a scene cut: the person leaves now, not person_unseen_s later
  events.clear();
  CHECK(pipe.leave(t, 7, events) && events.size() == 1 && events[0].type == PipelineEvent::kLeft && events[0].t == t);
  CHECK(pipe.n_active() == 0 && pipe.engagement(7) == nullptr);
  CHECK(!pipe.leave(t, 7, events) && events.size() == 1);  // not active any more: nothing
}

int main() {
  test_pipeline_no_heap_allocation_per_frame();
  return hri_intent::test::finish("test_pipeline");
}
