// The HMM bank against each model's own forward recursion.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "harness.hpp"
#include "hri_intent/hmm.hpp"

using namespace hri_intent;
using hri_intent::test::throws;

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
  for (VectorIsa isa : {VectorIsa::Portable, VectorIsa::Neon, VectorIsa::Avx2, VectorIsa::Avx512}) {
    if (best_isa(isa) != isa) continue;  // not on this CPU (the bank would run the portable kernel)
    double worst = 0;  // relative to max(1, |log-likelihood|)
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
        worst = std::max(worst, std::abs(out[m] - ref) / std::max(1.0, std::abs(ref)));
      }
    }
    std::printf("%s HMM bank: log-likelihoods within %.2g (relative) of each model's own recursion\n", isa_name(isa),
                worst);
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
  return hri_intent::test::finish("test_hmm");
}
