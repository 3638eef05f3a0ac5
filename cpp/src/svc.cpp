#include "hri_intent/svc.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "spatial.hpp"

namespace hri_intent {

using detail::widest_axis;

SvcClassifier::SvcClassifier(SvcParams p, VectorIsa max_isa) : p_(std::move(p)) {
  const int nc = static_cast<int>(p_.classes.size());
  const int npair = nc * (nc - 1) / 2;
  if (nc < 2 || nc > kMaxClasses) throw InvalidArgument("SVC: needs 2.." + std::to_string(kMaxClasses) + " classes");
  if (static_cast<int>(p_.n_support.size()) != nc)
    throw InvalidArgument("SVC: n_support must have one entry per class");
  long total = 0;
  for (int n : p_.n_support) {
    if (n < 0) throw InvalidArgument("SVC: negative n_support");
    total += n;
  }
  if (total != p_.support_vectors.rows() || total == 0)
    throw InvalidArgument("SVC: n_support does not add up to the number of support vectors");
  if (p_.dual_coef.rows() != nc - 1 || p_.dual_coef.cols() != total)
    throw InvalidArgument("SVC: dual_coef must be (n_classes - 1) x n_support_vectors");
  if (static_cast<int>(p_.intercept.size()) != npair)
    throw InvalidArgument("SVC: intercept must have one value per class pair");
  if (!p_.prob_a.empty() || !p_.prob_b.empty()) {
    if (static_cast<int>(p_.prob_a.size()) != npair || static_cast<int>(p_.prob_b.size()) != npair)
      throw InvalidArgument("SVC: probA/probB must have one value per class pair");
  }
  if (!(p_.gamma > 0) || !std::isfinite(p_.gamma)) throw InvalidArgument("SVC: gamma must be finite and > 0");
  if (!p_.support_vectors.allFinite() || !p_.dual_coef.allFinite()) throw InvalidArgument("SVC: non-finite parameters");
  for (double v : p_.intercept)
    if (!std::isfinite(v)) throw InvalidArgument("SVC: non-finite intercept");
  for (size_t i = 0; i < p_.prob_a.size(); ++i)
    if (!std::isfinite(p_.prob_a[i]) || !std::isfinite(p_.prob_b[i]))
      throw InvalidArgument("SVC: non-finite probA/probB");
  build_blocks();
  build_expansion();
  kernels_ = rbf_kernels(best_isa(max_isa));
}

static int pair_index(int i, int j, int nc) {  // i < j, libsvm order
  return i * nc - i * (i + 1) / 2 + (j - i - 1);
}

namespace {
// Orders support vectors so that each block of kSvBlock is spatially compact:
// recursive median splits along the widest feature (a k-d tree's leaf order).
void kd_order(const RowMatrixXd& X, std::vector<Eigen::Index>& idx, size_t lo, size_t hi, size_t leaf) {
  if (hi - lo <= leaf) return;
  const Eigen::Index axis = widest_axis(X, idx, lo, hi).first;
  // split on a multiple of the leaf size so that leaves stay whole blocks
  const size_t mid = lo + ((hi - lo) / 2 + leaf - 1) / leaf * leaf;
  if (mid >= hi) return;
  std::nth_element(idx.begin() + lo, idx.begin() + mid, idx.begin() + hi,
                   [&](Eigen::Index a, Eigen::Index b) { return X(a, axis) < X(b, axis); });
  kd_order(X, idx, lo, mid, leaf);
  kd_order(X, idx, mid, hi, leaf);
}
}  // namespace

void SvcClassifier::build_blocks() {
  const Eigen::Index nsv = p_.support_vectors.rows(), d = p_.support_vectors.cols();
  std::vector<Eigen::Index> idx(nsv);
  for (Eigen::Index i = 0; i < nsv; ++i) idx[i] = i;
  kd_order(p_.support_vectors, idx, 0, idx.size(), kSvBlock);
  std::vector<int> class_of;  // support vectors come grouped by class
  for (int c = 0; c < n_classes(); ++c) class_of.insert(class_of.end(), p_.n_support[c], c);
  sv_class_.resize(nsv);
  for (Eigen::Index k = 0; k < nsv; ++k) sv_class_[k] = class_of[idx[k]];
  // Columns padded to whole blocks: copies of the last support vector with
  // coefficient 0 (they leave the boxes and the sums unchanged).
  const Eigen::Index nb = (nsv + kSvBlock - 1) / kSvBlock, padded = nb * kSvBlock;
  sv_t_.resize(d, padded);
  coef_t_ = RowMatrixXd::Zero(std::max(1, n_classes() - 1), padded);
  for (Eigen::Index k = 0; k < padded; ++k)
    sv_t_.col(k) = p_.support_vectors.row(idx[std::min(k, nsv - 1)]).transpose();
  for (Eigen::Index k = 0; k < nsv; ++k) coef_t_.col(k) = p_.dual_coef.col(idx[k]);
  box_lo_.resize(d, nb);
  box_hi_.resize(d, nb);
  skip_dist2_.assign(nb, 0.0);
  for (Eigen::Index b = 0; b < nb; ++b) {
    const Eigen::Index s0 = b * kSvBlock;
    box_lo_.col(b) = sv_t_.middleCols(s0, kSvBlock).rowwise().minCoeff();
    box_hi_.col(b) = sv_t_.middleCols(s0, kSvBlock).rowwise().maxCoeff();
    // All terms of the block together stay below kSkipTerm (absolute, on the
    // decision values) when exp(-gamma d_min^2) sum|coef| < kSkipTerm, i.e.
    // d_min^2 > log(sum|coef| / kSkipTerm) / gamma.
    const double l1 = coef_t_.middleCols(s0, kSvBlock).cwiseAbs().sum();
    skip_dist2_[b] = l1 > kSkipTerm ? std::log(l1 / kSkipTerm) / p_.gamma : -1.0;
  }
  // No block is far from x when |x - m| + d_min(m, box_b) <= sqrt(skip_b) for
  // every b (triangle inequality), m the support vectors' mean: inside that
  // ball (shrunk by 1e-9 against rounding) the skip tests are not needed.
  centre_ = p_.support_vectors.colwise().mean().transpose();
  double radius = std::numeric_limits<double>::infinity();
  for (Eigen::Index b = 0; b < nb; ++b) {
    double d2 = 0.0;
    for (Eigen::Index c = 0; c < d; ++c) {
      const double gap = std::max(std::max(box_lo_(c, b) - centre_[c], centre_[c] - box_hi_(c, b)), 0.0);
      d2 += gap * gap;
    }
    radius = std::min(radius, skip_dist2_[b] >= 0 ? std::sqrt(skip_dist2_[b]) - std::sqrt(d2) : -1.0);
  }
  near_radius2_ = radius > 0 ? radius * radius * (1 - 1e-9) : -1.0;
}

bool SvcClassifier::near_every_block(const double* x) const {
  double d2 = 0.0;
  for (Eigen::Index c = 0; c < centre_.size(); ++c) d2 += (x[c] - centre_[c]) * (x[c] - centre_[c]);
  return d2 < near_radius2_;
}

// One feature, two classes (the posture model): the decision function is a
// 1-D Gauss transform, sum_i c_i exp(-g (x - s_i)^2). Around the centre m of
// the support vectors, with t = x - m and u_i = s_i - m,
//   exp(-g (t - u_i)^2) = exp(-g t^2) exp(-g u_i^2) exp(2 g t u_i),
// and the last factor's Taylor series gives
//   f(x) = exp(-g t^2) sum_n A_n t^n,  A_n = sum_i c_i exp(-g u_i^2) (2 g u_i)^n / n!.
// Cut after N terms, the error is at most
//   sum|c_i| exp(-g t^2) a^N / N! e^a,  a = 2 g |t| max|u_i|,
// whose logarithm in |t| peaks at s* = (U + sqrt(U^2 + 2N/g)) / 2 (U = max|u_i|).
// The expansion is used when that peak is below kSkipTerm for some N <= 64,
// i.e. for every x (the kernel is smooth over the support vectors' span),
// and the rounding of the terms, below sum|c_i| e^(g U^2) ulp, stays small.
void SvcClassifier::build_expansion() {
  taylor_.clear();
  if (n_features() != 1 || n_classes() != 2) return;
  const Eigen::Index nsv = p_.support_vectors.rows();
  const double lo = p_.support_vectors.col(0).minCoeff(), hi = p_.support_vectors.col(0).maxCoeff();
  const double m = 0.5 * (lo + hi), U = 0.5 * (hi - lo), g = p_.gamma;
  const double l1 = p_.dual_coef.row(0).cwiseAbs().sum();
  if (!(l1 > 0) || g * U * U > 4.0) return;
  constexpr int kMaxTerms = 64;
  int N = 0;
  for (int n = 8; n <= kMaxTerms && N == 0; ++n) {
    const double s = 0.5 * (U + std::sqrt(U * U + 2.0 * n / g));
    const double a = 2 * g * s * U;
    const double log_bound = std::log(l1) - g * s * s + n * std::log(a) - std::lgamma(n + 1.0) + a;
    if (log_bound < std::log(kSkipTerm)) N = n;
  }
  if (N == 0) return;
  std::vector<double> A(N, 0.0);
  for (Eigen::Index i = 0; i < nsv; ++i) {
    const double u = p_.support_vectors(i, 0) - m;
    double term = p_.dual_coef(0, i) * std::exp(-g * u * u);  // c_i exp(-g u^2) (2 g u)^n / n!
    for (int n = 0; n < N; ++n) {
      A[n] += term;
      term *= 2 * g * u / (n + 1);
    }
  }
  taylor_.assign(A.rbegin(), A.rend());  // highest power first (Horner)
  taylor_centre_ = m;
  // Beyond this |t| every term exp(-g (x - s_i)^2) is below e^-800, i.e. 0 in
  // double (the direct sum gives the intercept); the powers t^n would overflow.
  taylor_far_ = U + std::sqrt(800.0 / g);
}

// Kernel values exp(-gamma |sv - x|^2) of the block of support vectors
// starting at s0, with the vector kernels or else Eigen's vectorised exp.
void SvcClassifier::block_kernel_values(Eigen::Index s0, const double* x, double* kv) const {
  const Eigen::Index d = sv_t_.rows();
  if (kernels_.available()) {
    kernels_.values(RbfSupport{sv_t_.data(), sv_t_.cols(), static_cast<int>(d)}, s0, s0 + kSvBlock, x, -p_.gamma, kv);
    return;
  }
  Eigen::Map<Eigen::Array<double, kSvBlock, 1>> k(kv);
  k.setZero();
  for (Eigen::Index c = 0; c < d; ++c) k += (sv_t_.row(c).segment(s0, kSvBlock).transpose().array() - x[c]).square();
  k = (k * -p_.gamma).exp();
}

// far[i] for blocks b0 + i, i < n <= kFarChunk: the squared distance from x
// to the block's box beyond skip_dist2_, feature by feature over the blocks
// (a loop the compiler vectorises; a NaN feature skips nothing).
void SvcClassifier::far_blocks(const double* x, Eigen::Index b0, int n, bool* far) const {
  std::array<double, kFarChunk> d2{};
  for (Eigen::Index c = 0; c < box_lo_.rows(); ++c) {
    const double xc = x[c];
    const double* lo = box_lo_.row(c).data() + b0;
    const double* hi = box_hi_.row(c).data() + b0;
    for (int i = 0; i < n; ++i) {
      const double gap = std::max(std::max(lo[i] - xc, xc - hi[i]), 0.0);
      d2[i] += gap * gap;
    }
  }
  for (int i = 0; i < n; ++i) far[i] = d2[i] > skip_dist2_[b0 + i];
}

void SvcClassifier::decision_values(const double* x, double* dec) const {
  if (!taylor_.empty()) {  // see build_expansion
    const double t = x[0] - taylor_centre_;
    if (!(std::abs(t) < taylor_far_)) {
      dec[0] = p_.intercept[0];
      return;
    }
    double p = 0.0;
    for (double a : taylor_) p = p * t + a;
    dec[0] = std::exp(-p_.gamma * t * t) * p + p_.intercept[0];
    return;
  }
  const int nc = n_classes();
  const int npair = nc * (nc - 1) / 2;
  for (int q = 0; q < npair; ++q) dec[q] = 0.0;
  const Eigen::Index nsv = sv_t_.cols(), d = sv_t_.rows();
  // Blocks whose bounding box is too far from x to matter are skipped (see
  // build_blocks); their flags come kFarChunk blocks at a time.
  const Eigen::Index nb = nsv / kSvBlock;
  std::array<bool, kFarChunk> far;
  if (nc == 2 && kernels_.available()) {  // runs of kept blocks in one call
    const RbfSupport sv{sv_t_.data(), nsv, static_cast<int>(d)};
    Eigen::Index start = 0;  // first kept block not summed yet
    for (Eigen::Index b0 = near_every_block(x) ? nb : 0; b0 < nb; b0 += kFarChunk) {
      const int n = static_cast<int>(std::min<Eigen::Index>(kFarChunk, nb - b0));
      far_blocks(x, b0, n, far.data());
      for (int i = 0; i < n; ++i) {
        if (!far[i]) continue;
        if (start < b0 + i)
          dec[0] += kernels_.weighted_sum(sv, start * kSvBlock, (b0 + i) * kSvBlock, x, -p_.gamma, coef_t_.data());
        start = b0 + i + 1;
      }
    }
    if (start < nb) dec[0] += kernels_.weighted_sum(sv, start * kSvBlock, nsv, x, -p_.gamma, coef_t_.data());
    dec[0] += p_.intercept[0];
    return;
  }
  alignas(64) std::array<double, kSvBlock> kv;
  const bool near_all = near_every_block(x);
  for (Eigen::Index b0 = 0; b0 < nb; b0 += kFarChunk) {
    const int nf = static_cast<int>(std::min<Eigen::Index>(kFarChunk, nb - b0));
    if (near_all) far.fill(false);
    else far_blocks(x, b0, nf, far.data());
    for (int f = 0; f < nf; ++f) {
      if (far[f]) continue;
      const Eigen::Index s0 = (b0 + f) * kSvBlock;
      block_kernel_values(s0, x, kv.data());
      if (nc == 2) {
        dec[0] += coef_t_.row(0).segment(s0, kSvBlock).dot(Eigen::Map<const Eigen::RowVectorXd>(kv.data(), kSvBlock));
        continue;
      }
      const Eigen::Index n = std::min<Eigen::Index>(kSvBlock, static_cast<Eigen::Index>(sv_class_.size()) - s0);
      for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::Index s = s0 + i;
        const int ci = sv_class_[s];
        // libsvm layout: an SV of class i holds the coefficient of pair (i, j) in
        // row j - 1 when j > i and in row j when j < i.
        for (int j = 0; j < nc; ++j) {
          if (j == ci) continue;
          const double coef = j > ci ? coef_t_(j - 1, s) : coef_t_(j, s);
          dec[j > ci ? pair_index(ci, j, nc) : pair_index(j, ci, nc)] += coef * kv[i];
        }
      }
    }
  }
  for (int q = 0; q < npair; ++q) dec[q] += p_.intercept[q];
}

double SvcClassifier::decision_function_binary(const double* x) const {
  if (n_classes() != 2) throw InvalidArgument("SVC: decision_function_binary needs two classes");
  double dec;
  decision_values(x, &dec);
  return -dec;
}

void SvcClassifier::decision_function_ovr(const double* x, double* ovr) const {
  if (n_classes() < 3) throw InvalidArgument("SVC: decision_function_ovr needs three or more classes");
  std::array<double, kMaxClasses*(kMaxClasses - 1) / 2> dec;
  decision_values(x, dec.data());
  ovr_decision_values(n_classes(), dec.data(), ovr);
}

int SvcClassifier::decision_function_width() const {
  const int nc = n_classes();
  if (nc == 2) return 1;
  return p_.decision_function_shape == DecisionShape::Ovr ? nc : nc * (nc - 1) / 2;
}

void SvcClassifier::decision_function(const double* x, double* out) const {
  if (n_classes() == 2) out[0] = decision_function_binary(x);
  else if (p_.decision_function_shape == DecisionShape::Ovr) decision_function_ovr(x, out);
  else decision_values(x, out);
}

int SvcClassifier::predict(const double* x) const {
  const int nc = n_classes();
  std::array<double, kMaxClasses*(kMaxClasses - 1) / 2> dec;
  std::array<int, kMaxClasses> votes{};
  decision_values(x, dec.data());
  int q = 0;
  for (int i = 0; i < nc; ++i)
    for (int j = i + 1; j < nc; ++j, ++q) ++votes[dec[q] > 0 ? i : j];
  return p_.classes[std::max_element(votes.begin(), votes.begin() + nc) - votes.begin()];
}

void SvcClassifier::predict_proba(const double* x, double* probs) const {
  if (!has_probability()) throw InvalidArgument("SVC: model was trained without probability estimates");
  std::array<double, kMaxClasses*(kMaxClasses - 1) / 2> dec;
  decision_values(x, dec.data());
  proba_from_decision_values(dec.data(), probs);
}

void SvcClassifier::proba_from_decision_values(const double* dec, double* probs) const {
  if (!has_probability()) throw InvalidArgument("SVC: model was trained without probability estimates");
  const int nc = n_classes();
  constexpr double kMinProb = 1e-7;
  double r[kMaxClasses][kMaxClasses];
  int q = 0;
  for (int i = 0; i < nc; ++i)
    for (int j = i + 1; j < nc; ++j, ++q) {
      r[i][j] = std::min(std::max(platt_probability(dec[q], p_.prob_a[q], p_.prob_b[q]), kMinProb), 1 - kMinProb);
      r[j][i] = 1 - r[i][j];
    }
  pairwise_coupling(nc, r, probs);
}

}  // namespace hri_intent
