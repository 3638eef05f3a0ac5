#include "hri_intent/vector_kernels.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>

// Only intrinsics and file-local functions here: each x86 function carries
// its own target attribute, so no code compiled for AVX-512 can be shared
// with (and picked by the linker for) the rest of the core. The AVX-512, AVX2
// and NEON versions mirror each other line for line (the same algorithm at 8,
// 4 and 2 lanes): a change to one is a change to all, and
// cpp/tests/test_vector_kernels.cpp and test_hmm.cpp check each instruction
// set the CPU has (tools/run_aarch64_tests.sh runs them for NEON under qemu).

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(HRI_INTENT_NO_VECTOR_KERNELS)
#define HRI_INTENT_X86_KERNELS 1
#include <immintrin.h>
// GCC 12 reports its own _mm512_undefined_pd() inside the AVX-512 intrinsics
// (max, roundscale) as "used uninitialized" once inlined: a false positive.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#endif

// AArch64 always has Advanced SIMD (NEON) with double lanes and FMA: no
// run-time check, no target attribute.
#if defined(__aarch64__) && !defined(HRI_INTENT_NO_VECTOR_KERNELS)
#define HRI_INTENT_NEON_KERNELS 1
#include <arm_neon.h>
#endif

namespace hri_intent {

const char* isa_name(VectorIsa isa) {
  switch (isa) {
    case VectorIsa::Avx512: return "avx512f";
    case VectorIsa::Avx2: return "avx2+fma";
    case VectorIsa::Neon: return "neon";
    default: return "portable";
  }
}

namespace {

// ---- HMM bank forward. The recursion is plain C++ (bank_forward_impl); its
// inner step na_j = (sum_i a_i P(i -> j)) P(obs | j) comes per instruction set.
// Columns go in chunks of 8 (one zmm or two ymm accumulators held in
// registers over the states i).
struct PropagatePortable {
  static void run(const double* a, const double* A, int S, int w, const double* e, double* na) {
    for (int c = 0; c < w; c += 8) {
      double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      for (int i = 0; i < S; ++i)
        for (int j = 0; j < 8; ++j) acc[j] += a[i] * A[static_cast<std::ptrdiff_t>(i) * w + c + j];
      for (int j = 0; j < 8; ++j) na[c + j] = acc[j] * e[c + j];
    }
  }
};

#ifdef HRI_INTENT_X86_KERNELS
struct PropagateAvx2 {
  __attribute__((target("avx2,fma"))) static void run(const double* a, const double* A, int S, int w, const double* e,
                                                      double* na) {
    for (int c = 0; c < w; c += 8) {
      __m256d lo = _mm256_setzero_pd(), hi = _mm256_setzero_pd();
      for (int i = 0; i < S; ++i) {
        const __m256d ai = _mm256_set1_pd(a[i]);
        const double* row = A + static_cast<std::ptrdiff_t>(i) * w + c;
        lo = _mm256_fmadd_pd(ai, _mm256_loadu_pd(row), lo);
        hi = _mm256_fmadd_pd(ai, _mm256_loadu_pd(row + 4), hi);
      }
      _mm256_storeu_pd(na + c, _mm256_mul_pd(lo, _mm256_loadu_pd(e + c)));
      _mm256_storeu_pd(na + c + 4, _mm256_mul_pd(hi, _mm256_loadu_pd(e + c + 4)));
    }
  }
};

struct PropagateAvx512 {
  __attribute__((target("avx512f"))) static void run(const double* a, const double* A, int S, int w, const double* e,
                                                     double* na) {
    for (int c = 0; c < w; c += 8) {
      __m512d acc = _mm512_setzero_pd();
      for (int i = 0; i < S; ++i)
        acc = _mm512_fmadd_pd(_mm512_set1_pd(a[i]), _mm512_loadu_pd(A + static_cast<std::ptrdiff_t>(i) * w + c), acc);
      _mm512_storeu_pd(na + c, _mm512_mul_pd(acc, _mm512_loadu_pd(e + c)));
    }
  }
};
#endif

#ifdef HRI_INTENT_NEON_KERNELS
struct PropagateNeon {
  static void run(const double* a, const double* A, int S, int w, const double* e, double* na) {
    for (int c = 0; c < w; c += 8) {
      float64x2_t acc0 = vdupq_n_f64(0.0), acc1 = acc0, acc2 = acc0, acc3 = acc0;
      for (int i = 0; i < S; ++i) {
        const float64x2_t ai = vdupq_n_f64(a[i]);
        const double* row = A + static_cast<std::ptrdiff_t>(i) * w + c;
        acc0 = vfmaq_f64(acc0, ai, vld1q_f64(row));
        acc1 = vfmaq_f64(acc1, ai, vld1q_f64(row + 2));
        acc2 = vfmaq_f64(acc2, ai, vld1q_f64(row + 4));
        acc3 = vfmaq_f64(acc3, ai, vld1q_f64(row + 6));
      }
      vst1q_f64(na + c, vmulq_f64(acc0, vld1q_f64(e + c)));
      vst1q_f64(na + c + 2, vmulq_f64(acc1, vld1q_f64(e + c + 2)));
      vst1q_f64(na + c + 4, vmulq_f64(acc2, vld1q_f64(e + c + 4)));
      vst1q_f64(na + c + 6, vmulq_f64(acc3, vld1q_f64(e + c + 6)));
    }
  }
};
#endif

template <class Propagate>
void bank_forward_impl(const HmmBankView& b, const int* obs, int T, double* scratch, double* out) {
  constexpr double kRescaleBelow = 1e-100;  // far above underflow for every state's share
  const int w = b.width, M = b.n_models;
  double* alpha_all = scratch;  // M x w, unnormalised forward variables
  double* na = scratch + static_cast<std::ptrdiff_t>(M) * w;
  for (int m = 0; m < M; ++m) {
    double* a = alpha_all + static_cast<std::ptrdiff_t>(m) * w;
    const double* e = b.emit + (static_cast<std::ptrdiff_t>(m) * b.n_symbols + obs[0]) * w;
    const double* st = b.start + static_cast<std::ptrdiff_t>(m) * w;
    for (int j = 0; j < w; ++j) a[j] = st[j] * e[j];
    out[m] = 0.0;  // log of the scale factors taken out so far
  }
  // Time outside, models inside: the models' recursions are independent, so
  // consecutive ones overlap in the out-of-order core.
  for (int t = 0; t < T; ++t) {
    for (int m = 0; m < M; ++m) {
      if (out[m] == -HUGE_VAL) continue;
      double* a = alpha_all + static_cast<std::ptrdiff_t>(m) * w;
      if (t > 0) {
        Propagate::run(a, b.trans + static_cast<std::ptrdiff_t>(m) * w * w, b.n_states[m], w,
                       b.emit + (static_cast<std::ptrdiff_t>(m) * b.n_symbols + obs[t]) * w, na);
        std::memcpy(a, na, sizeof(double) * w);
      }
      double s = 0.0;
      for (int j = 0; j < w; ++j) s += a[j];
      if (!(s > 0)) {
        out[m] = -HUGE_VAL;
      } else if (t == T - 1) {
        out[m] += std::log(s);
      } else if (s < kRescaleBelow) {
        const double inv = 1.0 / s;
        for (int j = 0; j < w; ++j) a[j] *= inv;
        out[m] += std::log(s);
      }
    }
  }
}

}  // namespace

VectorIsa best_isa(VectorIsa max) {
#ifdef HRI_INTENT_X86_KERNELS
  __builtin_cpu_init();
  if (max >= VectorIsa::Avx512 && __builtin_cpu_supports("avx512f")) return VectorIsa::Avx512;
  if (max >= VectorIsa::Avx2 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return VectorIsa::Avx2;
#elif defined(HRI_INTENT_NEON_KERNELS)
  if (max >= VectorIsa::Neon) return VectorIsa::Neon;
#else
  (void)max;
#endif
  return VectorIsa::Portable;
}

HmmBankForward hmm_bank_forward(VectorIsa isa) {
  isa = best_isa(isa);
#ifdef HRI_INTENT_X86_KERNELS
  if (isa == VectorIsa::Avx512) return bank_forward_impl<PropagateAvx512>;
  if (isa == VectorIsa::Avx2) return bank_forward_impl<PropagateAvx2>;
#endif
#ifdef HRI_INTENT_NEON_KERNELS
  if (isa == VectorIsa::Neon) return bank_forward_impl<PropagateNeon>;
#endif
  return bank_forward_impl<PropagatePortable>;
}

#if defined(HRI_INTENT_X86_KERNELS) || defined(HRI_INTENT_NEON_KERNELS)
namespace {

// exp(t) for t <= 0: t = k ln2 + r with |r| <= ln2 / 2, exp(r) by the
// degree-10 polynomial with p(0) = 1 closest to it in relative error on that
// interval (minimax by Remez exchange; truncation below 3e-16 relative),
// times 2^k.
constexpr double kLog2e = 1.4426950408889634074;
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 split in two (fdlibm's)
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kMinArg = -708.0;  // 2^k stays a normal number above it
constexpr int kExpTerms = 11;
constexpr double kExpPoly[kExpTerms] = {2.777936716452809e-07,
                                        2.7645097698333887e-06,
                                        2.4801115966657225e-05,
                                        0.00019841157897245611,
                                        0.001388888925625238,
                                        0.008333333395864088,
                                        0.04166666666559336,
                                        0.16666666666524038,
                                        0.5000000000000083,
                                        1.000000000000009,
                                        1.0};  // highest degree first

// The sums take kRbfLanes = 16 support vectors per step, as four (AVX2),
// two (AVX-512) or eight (NEON) registers: one broadcast of x[c] per feature
// serves them all, and their four-to-eight exp chains are independent, so
// the polynomial's dependent multiply-adds of one overlap those of the others.

#ifdef HRI_INTENT_X86_KERNELS

// ---- AVX-512F: 8 lanes; roundscale and scalef do the rounding and the 2^k.
__attribute__((target("avx512f"))) inline __m512d exp_avx512(__m512d t) {
  t = _mm512_max_pd(_mm512_set1_pd(kMinArg), t);  // NaN in t stays NaN
  const __m512d k = _mm512_roundscale_pd(_mm512_mul_pd(t, _mm512_set1_pd(kLog2e)), _MM_FROUND_TO_NEAREST_INT);
  __m512d r = _mm512_fnmadd_pd(k, _mm512_set1_pd(kLn2Hi), t);
  r = _mm512_fnmadd_pd(k, _mm512_set1_pd(kLn2Lo), r);
  __m512d p = _mm512_set1_pd(kExpPoly[0]);
  for (int i = 1; i < kExpTerms; ++i) p = _mm512_fmadd_pd(p, r, _mm512_set1_pd(kExpPoly[i]));
  return _mm512_scalef_pd(p, k);
}

__attribute__((target("avx512f"))) inline void dist2_avx512(const RbfSupport& sv, std::ptrdiff_t i, const double* x,
                                                            __m512d d2[2]) {
  d2[0] = d2[1] = _mm512_setzero_pd();
  for (int c = 0; c < sv.n_features; ++c) {
    const __m512d xc = _mm512_set1_pd(x[c]);
    const double* s = sv.sv_t + c * sv.stride + i;
    for (int l = 0; l < 2; ++l) {
      const __m512d diff = _mm512_sub_pd(_mm512_loadu_pd(s + 8 * l), xc);
      d2[l] = _mm512_fmadd_pd(diff, diff, d2[l]);
    }
  }
}

__attribute__((target("avx512f"))) double weighted_sum_avx512(const RbfSupport& sv, std::ptrdiff_t begin,
                                                              std::ptrdiff_t end, const double* x, double neg_gamma,
                                                              const double* coef) {
  const __m512d ng = _mm512_set1_pd(neg_gamma);
  __m512d acc[2] = {_mm512_setzero_pd(), _mm512_setzero_pd()}, d2[2];
  for (std::ptrdiff_t i = begin; i < end; i += kRbfLanes) {
    dist2_avx512(sv, i, x, d2);
    for (int l = 0; l < 2; ++l)
      acc[l] = _mm512_fmadd_pd(_mm512_loadu_pd(coef + i + 8 * l), exp_avx512(_mm512_mul_pd(d2[l], ng)), acc[l]);
  }
  return _mm512_reduce_add_pd(_mm512_add_pd(acc[0], acc[1]));
}

__attribute__((target("avx512f"))) void values_avx512(const RbfSupport& sv, std::ptrdiff_t begin, std::ptrdiff_t end,
                                                      const double* x, double neg_gamma, double* kv) {
  const __m512d ng = _mm512_set1_pd(neg_gamma);
  __m512d d2[2];
  for (std::ptrdiff_t i = begin; i < end; i += kRbfLanes) {
    dist2_avx512(sv, i, x, d2);
    for (int l = 0; l < 2; ++l) _mm512_storeu_pd(kv + (i - begin) + 8 * l, exp_avx512(_mm512_mul_pd(d2[l], ng)));
  }
}

__attribute__((target("avx512f"))) double exp1_avx512(double t) {
  return _mm512_cvtsd_f64(exp_avx512(_mm512_set1_pd(t)));
}

// ---- AVX2 + FMA: 4 lanes; 2^k added to the exponent bits.
__attribute__((target("avx2,fma"))) inline __m256d exp_avx2(__m256d t) {
  const __m256d shifter = _mm256_set1_pd(6755399441055744.0);  // 1.5 * 2^52: adding it rounds to an integer
  t = _mm256_max_pd(_mm256_set1_pd(kMinArg), t);
  const __m256d kd = _mm256_fmadd_pd(t, _mm256_set1_pd(kLog2e), shifter);
  const __m256d k = _mm256_sub_pd(kd, shifter);
  __m256d r = _mm256_fnmadd_pd(k, _mm256_set1_pd(kLn2Hi), t);
  r = _mm256_fnmadd_pd(k, _mm256_set1_pd(kLn2Lo), r);
  __m256d p = _mm256_set1_pd(kExpPoly[0]);
  for (int i = 1; i < kExpTerms; ++i) p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(kExpPoly[i]));
  // The low bits of kd hold k in two's complement: k << 52 added to p's bits
  // adds k to its exponent (p in [0.7, 1.5], t >= kMinArg: the result stays
  // normal; a NaN's kd adds 0).
  return _mm256_castsi256_pd(_mm256_add_epi64(_mm256_castpd_si256(p), _mm256_slli_epi64(_mm256_castpd_si256(kd), 52)));
}

__attribute__((target("avx2,fma"))) inline void dist2_avx2(const RbfSupport& sv, std::ptrdiff_t i, const double* x,
                                                           __m256d d2[4]) {
  for (int l = 0; l < 4; ++l) d2[l] = _mm256_setzero_pd();
  for (int c = 0; c < sv.n_features; ++c) {
    const __m256d xc = _mm256_set1_pd(x[c]);
    const double* s = sv.sv_t + c * sv.stride + i;
    for (int l = 0; l < 4; ++l) {
      const __m256d diff = _mm256_sub_pd(_mm256_loadu_pd(s + 4 * l), xc);
      d2[l] = _mm256_fmadd_pd(diff, diff, d2[l]);
    }
  }
}

__attribute__((target("avx2,fma"))) double weighted_sum_avx2(const RbfSupport& sv, std::ptrdiff_t begin,
                                                             std::ptrdiff_t end, const double* x, double neg_gamma,
                                                             const double* coef) {
  const __m256d ng = _mm256_set1_pd(neg_gamma);
  __m256d acc[4], d2[4];
  for (int l = 0; l < 4; ++l) acc[l] = _mm256_setzero_pd();
  for (std::ptrdiff_t i = begin; i < end; i += kRbfLanes) {
    dist2_avx2(sv, i, x, d2);
    for (int l = 0; l < 4; ++l)
      acc[l] = _mm256_fmadd_pd(_mm256_loadu_pd(coef + i + 4 * l), exp_avx2(_mm256_mul_pd(d2[l], ng)), acc[l]);
  }
  const __m256d sum = _mm256_add_pd(_mm256_add_pd(acc[0], acc[1]), _mm256_add_pd(acc[2], acc[3]));
  const __m128d half = _mm_add_pd(_mm256_castpd256_pd128(sum), _mm256_extractf128_pd(sum, 1));
  return _mm_cvtsd_f64(_mm_add_sd(half, _mm_unpackhi_pd(half, half)));
}

__attribute__((target("avx2,fma"))) void values_avx2(const RbfSupport& sv, std::ptrdiff_t begin, std::ptrdiff_t end,
                                                     const double* x, double neg_gamma, double* kv) {
  const __m256d ng = _mm256_set1_pd(neg_gamma);
  __m256d d2[4];
  for (std::ptrdiff_t i = begin; i < end; i += kRbfLanes) {
    dist2_avx2(sv, i, x, d2);
    for (int l = 0; l < 4; ++l) _mm256_storeu_pd(kv + (i - begin) + 4 * l, exp_avx2(_mm256_mul_pd(d2[l], ng)));
  }
}

__attribute__((target("avx2,fma"))) double exp1_avx2(double t) { return _mm256_cvtsd_f64(exp_avx2(_mm256_set1_pd(t))); }

#endif  // HRI_INTENT_X86_KERNELS

#ifdef HRI_INTENT_NEON_KERNELS
// ---- NEON: 2 lanes per register; 2^k added to the exponent bits, as AVX2.
inline float64x2_t exp_neon(float64x2_t t) {
  t = vmaxq_f64(vdupq_n_f64(kMinArg), t);  // NaN in t stays NaN
  const float64x2_t k = vrndnq_f64(vmulq_f64(t, vdupq_n_f64(kLog2e)));  // to nearest, ties to even
  float64x2_t r = vfmsq_f64(t, k, vdupq_n_f64(kLn2Hi));
  r = vfmsq_f64(r, k, vdupq_n_f64(kLn2Lo));
  float64x2_t p = vdupq_n_f64(kExpPoly[0]);
  for (int i = 1; i < kExpTerms; ++i) p = vfmaq_f64(vdupq_n_f64(kExpPoly[i]), p, r);
  // k << 52 added to p's bits adds k to its exponent (k is NaN's 0 for a NaN t: p carries the NaN)
  return vreinterpretq_f64_s64(vaddq_s64(vreinterpretq_s64_f64(p), vshlq_n_s64(vcvtq_s64_f64(k), 52)));
}

// Squared distances of the kRbfLanes = 16 support vectors from i on, in eight registers.
inline void dist2_neon(const RbfSupport& sv, std::ptrdiff_t i, const double* x, float64x2_t d2[8]) {
  for (int l = 0; l < 8; ++l) d2[l] = vdupq_n_f64(0.0);
  for (int c = 0; c < sv.n_features; ++c) {
    const float64x2_t xc = vdupq_n_f64(x[c]);
    const double* s = sv.sv_t + c * sv.stride + i;
    for (int l = 0; l < 8; ++l) {
      const float64x2_t diff = vsubq_f64(vld1q_f64(s + 2 * l), xc);
      d2[l] = vfmaq_f64(d2[l], diff, diff);
    }
  }
}

double weighted_sum_neon(const RbfSupport& sv, std::ptrdiff_t begin, std::ptrdiff_t end, const double* x,
                         double neg_gamma, const double* coef) {
  const float64x2_t ng = vdupq_n_f64(neg_gamma);
  float64x2_t acc[4], d2[8];
  for (int l = 0; l < 4; ++l) acc[l] = vdupq_n_f64(0.0);
  for (std::ptrdiff_t i = begin; i < end; i += kRbfLanes) {
    dist2_neon(sv, i, x, d2);
    for (int l = 0; l < 8; ++l)
      acc[l % 4] = vfmaq_f64(acc[l % 4], vld1q_f64(coef + i + 2 * l), exp_neon(vmulq_f64(d2[l], ng)));
  }
  return vaddvq_f64(vaddq_f64(vaddq_f64(acc[0], acc[1]), vaddq_f64(acc[2], acc[3])));
}

void values_neon(const RbfSupport& sv, std::ptrdiff_t begin, std::ptrdiff_t end, const double* x, double neg_gamma,
                 double* kv) {
  const float64x2_t ng = vdupq_n_f64(neg_gamma);
  float64x2_t d2[8];
  for (std::ptrdiff_t i = begin; i < end; i += kRbfLanes) {
    dist2_neon(sv, i, x, d2);
    for (int l = 0; l < 8; ++l) vst1q_f64(kv + (i - begin) + 2 * l, exp_neon(vmulq_f64(d2[l], ng)));
  }
}

double exp1_neon(double t) { return vgetq_lane_f64(exp_neon(vdupq_n_f64(t)), 0); }
#endif  // HRI_INTENT_NEON_KERNELS

}  // namespace

RbfKernels rbf_kernels(VectorIsa isa) {
  RbfKernels k;
  if (isa == VectorIsa::Portable || best_isa(isa) != isa) return k;
  k.isa = isa;
#ifdef HRI_INTENT_X86_KERNELS
  if (isa == VectorIsa::Avx512) {
    k.weighted_sum = weighted_sum_avx512;
    k.values = values_avx512;
    k.exp = exp1_avx512;
  } else {
    k.weighted_sum = weighted_sum_avx2;
    k.values = values_avx2;
    k.exp = exp1_avx2;
  }
#else
  k.weighted_sum = weighted_sum_neon;
  k.values = values_neon;
  k.exp = exp1_neon;
#endif
  return k;
}
#else
RbfKernels rbf_kernels(VectorIsa) { return RbfKernels{}; }
#endif

}  // namespace hri_intent
