// The RBF kernel sets against std::exp / scalar sums, and the SVC through them against its portable path.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "harness.hpp"
#include "hri_intent/classifiers.hpp"
#include "hri_intent/vector_kernels.hpp"

using namespace hri_intent;

// Each vector kernel set this CPU has: its exp against the C library, its
// sums against a scalar loop with std::exp on an uneven feature-major layout,
// and an SVC with them against the same SVC on the portable Eigen path.
static void test_rbf_kernels() {
  int tested = 0;
  for (VectorIsa isa : {VectorIsa::Neon, VectorIsa::Avx2, VectorIsa::Avx512}) {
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
    CHECK(worst < 6e-16);  // about 3 ulp
    std::printf("%s exp: worst relative error %.2g against std::exp on [-708, 0]\n", isa_name(isa), worst);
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
    for (VectorIsa isa : {VectorIsa::Neon, VectorIsa::Avx2, VectorIsa::Avx512}) {
      const SvcClassifier fast(p, isa);
      CHECK(fast.kernel_isa() == best_isa(isa));
      if (fast.kernel_isa() != isa) continue;  // not on this CPU (checked: it falls back)
      double worst = 0;
      for (int q = 0; q < 50; ++q) {
        const double x[2] = {std::sin(2.1 * q) * 4, std::cos(0.4 * q) * 3};
        double a[3], b[3];
        fast.decision_values(x, a);
        portable.decision_values(x, b);
        for (int j = 0; j < nc * (nc - 1) / 2; ++j) {
          CHECK_NEAR(a[j], b[j], 1e-13);
          worst = std::max(worst, std::abs(a[j] - b[j]));
        }
      }
      std::printf("%s SVC (%d classes): decision values within %.2g of the portable path\n", isa_name(isa), nc, worst);
    }
  }
}

int main() {
  test_rbf_kernels();
  return hri_intent::test::finish("test_vector_kernels");
}
