// Gaussian (RBF) kernel sums over support vectors, the inner loop of every SVC
// prediction, in AVX-512 and AVX2+FMA with an exp of our own (polynomial, no
// division), picked at run time from what the CPU has. Elsewhere (other CPUs,
// other compilers) SvcClassifier keeps its portable Eigen loop. Results agree
// with std::exp to about 1 ulp per term.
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
constexpr std::ptrdiff_t kRbfLanes = 8;

enum class RbfIsa { Portable, Avx2, Avx512 };

struct RbfKernels {
  RbfIsa isa = RbfIsa::Portable;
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
/// (available() false: use the portable path).
RbfKernels rbf_kernels(RbfIsa isa);
/// The fastest set this CPU runs (empty on CPUs / builds without AVX2).
RbfKernels best_rbf_kernels();
const char* rbf_isa_name(RbfIsa isa);

}  // namespace hri_intent
