// The core's two hot inner loops, compiled for AVX-512, AVX2+FMA and the
// baseline on x86-64 and picked at run time from what the CPU has, and for
// NEON (Advanced SIMD, part of every AArch64 CPU) on aarch64 (the caller
// keeps the chosen function pointers; nothing global):
// - Gaussian (RBF) kernel sums over support vectors, the inner loop of every
//   SVC prediction, with an exp of our own (polynomial, no division) that
//   agrees with std::exp to within 3 ulp (test_vector_kernels bounds the
//   relative error by 6e-16). Without AVX2 or NEON SvcClassifier keeps
//   its portable Eigen loop.
// - The forward algorithm of a whole bank of HMMs at once (one gesture
//   scored against every model), models interleaved so that their independent
//   recursions overlap in the CPU.
#pragma once

#include <cstddef>

namespace hri_intent {

/// Support vectors stored feature-major: feature c of support vector i at
/// sv_t[c * stride + i]. Ranges [begin, end) given to the kernels must be
/// multiples of kRbfLanes and lie inside the stored (padded) columns.
struct RbfSupport {
  const double* sv_t;
  std::ptrdiff_t stride;
  int n_features;
};
constexpr std::ptrdiff_t kRbfLanes = 16;

/// In order of width: NEON's 2 doubles per register, AVX2's 4, AVX-512's 8.
/// NEON exists only on aarch64, AVX2 / AVX-512 only on x86-64.
enum class VectorIsa { Portable, Neon, Avx2, Avx512 };

/// The widest instruction set at most `max` that this build and CPU run
/// (on aarch64: Neon for any max >= Neon).
VectorIsa best_isa(VectorIsa max = VectorIsa::Avx512);
const char* isa_name(VectorIsa isa);

struct RbfKernels {
  VectorIsa isa = VectorIsa::Portable;
  /// sum_{i in [begin, end)} coef[i] * exp(neg_gamma * |sv_i - x|^2)
  double (*weighted_sum)(const RbfSupport& sv, std::ptrdiff_t begin, std::ptrdiff_t end, const double* x,
                         double neg_gamma, const double* coef) = nullptr;
  /// kv[i - begin] = exp(neg_gamma * |sv_i - x|^2) for i in [begin, end)
  void (*values)(const RbfSupport& sv, std::ptrdiff_t begin, std::ptrdiff_t end, const double* x, double neg_gamma,
                 double* kv) = nullptr;
  /// the kernels' exp of one value t <= 0 (t < -708 gives about 3e-308, not a subnormal)
  double (*exp)(double t) = nullptr;
  bool available() const { return weighted_sum != nullptr; }
};

/// The kernels of `isa` if this build and CPU have them, else an empty set
/// (available() false, always for Portable: use the portable path).
RbfKernels rbf_kernels(VectorIsa isa);

/// A bank of categorical HMMs laid out for the forward kernel: each model's
/// states padded with zeros to `width`, a multiple of 8 (unreachable
/// states), model-major.
struct HmmBankView {
  int n_models = 0, width = 0, n_symbols = 0;
  const int* n_states = nullptr;  // per model, <= width
  const double* start = nullptr;  // n_models x width
  const double* trans = nullptr;  // n_models x width x width; row i: from state i
  const double* emit = nullptr;   // n_models x n_symbols x width; row s: P(symbol s | state)
};
/// out[m] = log P(obs[0..T) | model m) for every model, by the forward
/// algorithm rescaled only when the probabilities near underflow (the same
/// value as the per-step scaled recursion up to rounding); -inf if
/// impossible. obs must be valid symbols, T >= 1; scratch holds
/// (n_models + 1) * width doubles.
using HmmBankForward = void (*)(const HmmBankView& bank, const int* obs, int T, double* scratch, double* out);
/// The forward kernel for `isa` if this CPU runs it, else the portable one.
HmmBankForward hmm_bank_forward(VectorIsa isa);

}  // namespace hri_intent
