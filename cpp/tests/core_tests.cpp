// C++ unit tests of the core without Python (run by ctest; see tools/run_tests.sh).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <cstdlib>
#include <new>

#include "hri_intent/classifiers.hpp"
#include "hri_intent/pipeline.hpp"
#include "hri_intent/gaze.hpp"
#include "hri_intent/head_pose.hpp"
#include "hri_intent/hmm.hpp"
#include "hri_intent/intent.hpp"
#include "hri_intent/posture.hpp"
#include "hri_intent/vector_kernels.hpp"
#include "hri_intent/rotation.hpp"

using namespace hri_intent;

static int failures = 0;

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
#define CHECK(cond)                                                   \
  do {                                                                \
    if (!(cond)) {                                                    \
      std::printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);     \
      ++failures;                                                     \
    }                                                                 \
  } while (0)
#define CHECK_NEAR(a, b, tol) CHECK(std::abs((a) - (b)) <= (tol))

static bool throws(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument&) {
    return true;
  }
  return false;
}

static void test_rotations() {
  // rot_z(90 deg) maps x to y.
  const Vec3 y = rot_z(kPi / 2) * Vec3::UnitX();
  CHECK_NEAR(y.x(), 0.0, 1e-15);
  CHECK_NEAR(y.y(), 1.0, 1e-15);
  // Euler extraction inverts R = Rz Ry Rx.
  const Mat3 R = rot_z(0.3) * rot_y(-0.2) * rot_x(1.1);
  const Vec3 e = euler_from_matrix_thesis(R);
  CHECK_NEAR(e.x(), 1.1, 1e-12);
  CHECK_NEAR(e.y(), -0.2, 1e-12);
  CHECK_NEAR(e.z(), 0.3, 1e-12);
  // Axis-angle round trip at pi.
  const Vec3 v(0, kPi, 0);
  CHECK((axis_angle_to_matrix(matrix_to_axis_angle(axis_angle_to_matrix(v))) - rot_y(kPi)).norm() < 1e-12);
  CHECK(throws([] { look_at_alignment(Vec3(0, 0, -1)); }));
}

static void test_head_and_gaze() {
  const Vec3 p(0.4, -0.3, 1.2);
  const Mat3 facing = look_at_alignment(p);
  CHECK(face_direction_angles(p, facing).norm() < 1e-12);
  const Vec3 a = thesis_head_angles(Vec3(0, 0, 1), Mat3::Identity());
  CHECK_NEAR(std::abs(a.x()), kPi, 1e-12);
  CHECK_NEAR(std::abs(a.z()), kPi, 1e-12);
  // Hand-computed gaze point: 1 m away looking at (0.3, 0.4) on the camera plane.
  const GazePoint g = gaze_point(Vec3(0, 0, 1), Vec3(0.3, 0.4, -1));
  CHECK(g.hits_plane);
  CHECK_NEAR(g.distance_m, 0.5, 1e-12);
  CHECK_NEAR(gaze_score(0.0, 0.37), 1.0, 1e-15);
  CHECK_NEAR(gaze_score(0.37, 0.37), 0.5, 1e-15);
  CHECK_NEAR(gaze_score(2.0, 0.37), 0.0, 1e-15);
}

static void test_posture() {
  std::vector<double> j(75, 0.0);
  auto set = [&](int i, double x, double y) {
    j[3 * i] = x;
    j[3 * i + 1] = y;
    j[3 * i + 2] = 0.9;
  };
  set(body25::kNeck, 320, 200);
  set(body25::kRShoulder, 270, 200);
  set(body25::kLShoulder, 370, 200);
  set(body25::kMidHip, 320, 350);
  CHECK_NEAR(shoulder_width_px(j.data()), 100.0, 1e-12);
  CHECK_NEAR(shoulder_width_ratio(j.data()), 100.0 / 150.0, 1e-12);
  j[3 * body25::kLShoulder] = j[3 * body25::kLShoulder + 1] = 0;
  CHECK(std::isnan(shoulder_width_px(j.data())));
}

static void test_knn_worked_example() {
  // 1-D points 0, 1, 2, 10, 11 with labels 0, 0, 1, 1, 1; query 1.6, k = 3:
  // neighbours 2 (0.4), 1 (0.6), 0 (1.6) -> votes 2/3 class 0, 1/3 class 1.
  RowMatrixXd X(5, 1);
  X << 0, 1, 2, 10, 11;
  const KnnClassifier knn(X, {0, 0, 1, 1, 1}, 3);
  double probs[2];
  const double q = 1.6;
  knn.predict_proba(&q, probs);
  CHECK_NEAR(probs[0], 2.0 / 3.0, 1e-15);
  CHECK_NEAR(probs[1], 1.0 / 3.0, 1e-15);
  CHECK(knn.predict(&q) == 0);
  CHECK(throws([&] { KnnClassifier(X, {0, 1}, 1); }));
}

static void test_fusion() {
  FusionConfig cfg;
  const IntentScores s = fuse_scores(cfg, 1.0, 1.0, 0.0);
  CHECK_NEAR(s.fused, 0.62, 1e-15);
  CHECK(s.potential_intent);
  const IntentScores m = fuse_scores(cfg, std::nan(""), std::nan(""), 0.5);
  CHECK(m.measured == kPosture);
  CHECK_NEAR(m.fused, 0.5, 1e-15);
  CHECK(!fuse_scores(cfg, std::nan(""), std::nan(""), std::nan("")).potential_intent);
}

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
}

// Each vector kernel set this CPU has: its exp against the C library, its
// sums against a scalar loop with std::exp on an uneven feature-major layout,
// and an SVC with them against the same SVC on the portable Eigen path.
static void test_rbf_kernels() {
  int tested = 0;
  for (VectorIsa isa : {VectorIsa::Avx2, VectorIsa::Avx512}) {
    const RbfKernels k = rbf_kernels(isa);
    if (!k.available()) continue;
    ++tested;
    double worst = 0;
    for (int i = 0; i <= 200000; ++i) {
      const double t = -745.0 * i / 200000.0;
      const double ref = std::exp(t);
      if (t >= -708) worst = std::max(worst, std::abs(k.exp(t) - ref) / ref);
      else CHECK(k.exp(t) >= 0 && k.exp(t) <= 3.4e-308);
    }
    CHECK(worst < 4.5e-16);  // about 2 ulp
    CHECK(k.exp(0.0) == 1.0);
    CHECK(std::isnan(k.exp(std::nan(""))));
    const int d = 3, n = 40;
    const std::ptrdiff_t stride = 41;
    std::vector<double> sv(d * stride), coef(stride), kv(n);
    for (int c = 0; c < d; ++c)
      for (int i = 0; i < stride; ++i) sv[c * stride + i] = std::sin(1.0 + 7.0 * i + 3.0 * c) * (1 + c);
    for (int i = 0; i < stride; ++i) coef[i] = std::cos(0.3 * i) * 2.0;
    const double x[3] = {0.2, -0.4, 1.1}, gamma = 0.7;
    const RbfSupport view{sv.data(), stride, d};
    double sum_ref = 0;
    for (int i = 8; i < n; ++i) {
      double d2 = 0;
      for (int c = 0; c < d; ++c) d2 += (sv[c * stride + i] - x[c]) * (sv[c * stride + i] - x[c]);
      sum_ref += coef[i] * std::exp(-gamma * d2);
    }
    CHECK_NEAR(k.weighted_sum(view, 8, n, x, -gamma, coef.data()), sum_ref, 1e-14);
    k.values(view, 8, n, x, -gamma, kv.data());
    double sum_kv = 0;
    for (int i = 8; i < n; ++i) sum_kv += coef[i] * kv[i - 8];
    CHECK_NEAR(sum_kv, sum_ref, 1e-14);
  }
  std::printf("vector kernels tested: %d (best here: %s)\n", tested, isa_name(best_isa()));
  // A 2-class and a 3-class SVC, 70 support vectors in 2-D (not a whole number
  // of blocks), on both paths.
  for (int nc : {2, 3}) {
    SvcParams p;
    const int nsv = 70;
    p.support_vectors.resize(nsv, 2);
    for (int i = 0; i < nsv; ++i) {
      p.support_vectors(i, 0) = std::sin(0.7 * i) * 3;
      p.support_vectors(i, 1) = std::cos(1.3 * i) * 2;
    }
    p.n_support = nc == 2 ? std::vector<int>{30, 40} : std::vector<int>{20, 25, 25};
    p.dual_coef.resize(nc - 1, nsv);
    for (int r = 0; r < nc - 1; ++r)
      for (int i = 0; i < nsv; ++i) p.dual_coef(r, i) = std::sin(0.9 * i + r) * 0.8;
    p.intercept.assign(nc * (nc - 1) / 2, 0.1);
    p.prob_a.assign(nc * (nc - 1) / 2, -1.5);
    p.prob_b.assign(nc * (nc - 1) / 2, 0.05);
    for (int c = 0; c < nc; ++c) p.classes.push_back(c);
    p.gamma = 0.4;
    const SvcClassifier portable(p, VectorIsa::Portable);
    CHECK(portable.kernel_isa() == VectorIsa::Portable);
    for (VectorIsa isa : {VectorIsa::Avx2, VectorIsa::Avx512}) {
      const SvcClassifier fast(p, isa);
      CHECK(fast.kernel_isa() == best_isa(isa));
      for (int q = 0; q < 50; ++q) {
        const double x[2] = {std::sin(2.1 * q) * 4, std::cos(0.4 * q) * 3};
        double a[3], b[3];
        fast.decision_values(x, a);
        portable.decision_values(x, b);
        for (int j = 0; j < nc * (nc - 1) / 2; ++j) CHECK_NEAR(a[j], b[j], 1e-13);
      }
    }
  }
}

// The HMM bank on every instruction set against each model's own scaled
// forward recursion: widths 8, 16, 32 and a run-time one, long sequences (the
// rescaling path), a state that cannot be left and an impossible sequence.
static void test_hmm_bank() {
  std::vector<DiscreteHmm> models;
  const int K = 5;
  unsigned seed = 12345;
  auto uniform = [&] {
    seed = seed * 1103515245u + 12345u;
    return 0.05 + ((seed >> 8) & 0xffff) / 65536.0;
  };
  for (int S : {3, 11, 20, 40, 7}) {
    std::vector<double> start(S);
    RowMatrixXd trans(S, S), emit(S, K);
    double z = 0;
    for (double& v : start) z += (v = uniform());
    for (double& v : start) v /= z;
    for (int i = 0; i < S; ++i) {
      trans.row(i) = Eigen::RowVectorXd::NullaryExpr(S, [&](Eigen::Index) { return uniform(); });
      trans.row(i) /= trans.row(i).sum();
      emit.row(i) = Eigen::RowVectorXd::NullaryExpr(K, [&](Eigen::Index) { return uniform(); });
      emit.row(i) /= emit.row(i).sum();
    }
    if (S == 7) {  // symbol 4 impossible in every state; state 6 cannot be left
      emit.col(4).setZero();
      for (int i = 0; i < S; ++i) emit.row(i) /= emit.row(i).sum();
      trans.row(6).setZero();
    }
    models.emplace_back(start, trans, emit);
  }
  std::vector<int> obs(3000);
  for (size_t t = 0; t < obs.size(); ++t) obs[t] = static_cast<int>((t * 7 + t / 3) % 4);
  for (VectorIsa isa : {VectorIsa::Portable, VectorIsa::Avx2, VectorIsa::Avx512}) {
    // a copy outliving its original scores from its own tables
    auto original = std::make_unique<HmmBank>(models, isa);
    const HmmBank bank = *original;
    original.reset();
    for (int T : {1, 2, 10, 3000}) {
      std::vector<double> out(models.size());
      bank.log_likelihoods(obs.data(), T, out.data());
      for (size_t m = 0; m < models.size(); ++m) {
        const double ref = models[m].log_likelihood(obs.data(), T);
        CHECK(std::isfinite(out[m]));
        CHECK_NEAR(out[m], ref, 1e-12 * std::max(1.0, std::abs(ref)));
      }
    }
    std::vector<int> bad = {0, 4, 1};
    std::vector<double> out(models.size());
    bank.log_likelihoods(bad.data(), 3, out.data());
    CHECK(std::isinf(out[4]) && out[4] < 0 && std::isinf(models[4].log_likelihood(bad.data(), 3)));
    CHECK(std::isfinite(out[0]));
    CHECK(throws([&] { bank.log_likelihoods(bad.data(), 0, out.data()); }));
    bad[1] = K;
    CHECK(throws([&] { bank.log_likelihoods(bad.data(), 3, out.data()); }));
  }
}

int main() {
  test_hmm_bank();
  test_rbf_kernels();
  test_pipeline_no_heap_allocation_per_frame();
  test_rotations();
  test_head_and_gaze();
  test_posture();
  test_knn_worked_example();
  test_fusion();
  std::printf("core_tests: %s (%d failures)\n", failures ? "FAILED" : "ok", failures);
  return failures ? 1 : 0;
}
