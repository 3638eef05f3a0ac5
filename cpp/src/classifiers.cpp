#include "hri_intent/classifiers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace hri_intent {

namespace {
// The feature along which points idx[lo, hi) of X spread widest, and that spread.
template <class Index>
std::pair<Eigen::Index, double> widest_axis(const RowMatrixXd& X, const std::vector<Index>& idx, size_t lo, size_t hi) {
  Eigen::Index axis = 0;
  double widest = -1;
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    double mn = std::numeric_limits<double>::infinity(), mx = -mn;
    for (size_t i = lo; i < hi; ++i) {
      mn = std::min(mn, X(idx[i], c));
      mx = std::max(mx, X(idx[i], c));
    }
    if (mx - mn > widest) {
      widest = mx - mn;
      axis = c;
    }
  }
  return {axis, widest};
}

// Squared distance from x to the box [lo, hi] (0 inside), d features.
double box_distance2(const double* lo, const double* hi, const double* x, Eigen::Index d) {
  double s = 0.0;
  for (Eigen::Index c = 0; c < d; ++c) {
    const double gap = x[c] < lo[c] ? lo[c] - x[c] : (x[c] > hi[c] ? x[c] - hi[c] : 0.0);
    s += gap * gap;
  }
  return s;
}
}  // namespace

// ---------------------------------------------------------------- KNN

KnnClassifier::KnnClassifier(RowMatrixXd X, const std::vector<int>& labels, int k) : X_(std::move(X)), k_(k) {
  if (X_.rows() == 0 || X_.cols() == 0) throw InvalidArgument("KNN: training set is empty");
  if (static_cast<Eigen::Index>(labels.size()) != X_.rows())
    throw InvalidArgument("KNN: " + std::to_string(labels.size()) + " labels for " + std::to_string(X_.rows()) +
                          " training points");
  if (!X_.allFinite()) throw InvalidArgument("KNN: training points must be finite");
  if (k < 1 || k > kMaxK || k > X_.rows())
    throw InvalidArgument("KNN: k must be in 1.." + std::to_string(std::min<Eigen::Index>(kMaxK, X_.rows())));
  classes_ = labels;
  std::sort(classes_.begin(), classes_.end());
  classes_.erase(std::unique(classes_.begin(), classes_.end()), classes_.end());
  class_index_.reserve(labels.size());
  for (int l : labels)
    class_index_.push_back(static_cast<int>(std::lower_bound(classes_.begin(), classes_.end(), l) - classes_.begin()));
  if (X_.cols() > 1) build_tree();
  if (X_.cols() == 1) {
    sorted_index_.resize(X_.rows());
    for (Eigen::Index i = 0; i < X_.rows(); ++i) sorted_index_[i] = static_cast<int>(i);
    std::stable_sort(sorted_index_.begin(), sorted_index_.end(), [&](int a, int b) { return X_(a, 0) < X_(b, 0); });
    sorted_value_.resize(X_.rows());
    for (Eigen::Index i = 0; i < X_.rows(); ++i) sorted_value_[i] = X_(sorted_index_[i], 0);
  }
}

void KnnClassifier::build_tree() {
  const Eigen::Index n = X_.rows(), d = X_.cols();
  std::vector<int> idx(n);
  for (Eigen::Index i = 0; i < n; ++i) idx[i] = static_cast<int>(i);
  nodes_.clear();
  // Build by explicit recursion on index ranges; nodes_ in creation order.
  struct Range {
    int begin, end, node;
  };
  std::vector<Range> todo;
  nodes_.push_back({0, static_cast<int>(n), -1, -1});
  todo.push_back({0, static_cast<int>(n), 0});
  while (!todo.empty()) {
    const Range rg = todo.back();
    todo.pop_back();
    if (rg.end - rg.begin <= kLeaf) continue;
    const std::pair<Eigen::Index, double> split = widest_axis(X_, idx, rg.begin, rg.end);
    const Eigen::Index axis = split.first;
    if (!(split.second > 0)) continue;  // all points equal: a leaf, however many
    const int mid = rg.begin + (rg.end - rg.begin) / 2;
    std::nth_element(idx.begin() + rg.begin, idx.begin() + mid, idx.begin() + rg.end,
                     [&](int a, int b) { return X_(a, axis) < X_(b, axis); });
    const int l = static_cast<int>(nodes_.size());
    nodes_.push_back({rg.begin, mid, -1, -1});
    nodes_.push_back({mid, rg.end, -1, -1});
    nodes_[rg.node].left = l;
    nodes_[rg.node].right = l + 1;
    todo.push_back({rg.begin, mid, l});
    todo.push_back({mid, rg.end, l + 1});
  }
  xp_.resize(n, d);
  orig_ = idx;
  for (Eigen::Index i = 0; i < n; ++i) xp_.row(i) = X_.row(idx[i]);
  const Eigen::Index nn = static_cast<Eigen::Index>(nodes_.size());
  box_lo_.resize(nn, d);
  box_hi_.resize(nn, d);
  for (Eigen::Index k = 0; k < nn; ++k) {
    box_lo_.row(k) = xp_.middleRows(nodes_[k].begin, nodes_[k].end - nodes_[k].begin).colwise().minCoeff();
    box_hi_.row(k) = xp_.middleRows(nodes_[k].begin, nodes_[k].end - nodes_[k].begin).colwise().maxCoeff();
  }
}

// Same neighbours as the brute-force scan (all points nearer than the k-th
// distance D, then the lowest training indices among those exactly at D),
// found by bisection in the sorted values.
void KnnClassifier::predict_proba_1d(double x, double* probs) const {
  const int n = static_cast<int>(sorted_value_.size());
  auto dist = [&](int pos) {
    const double diff = sorted_value_[pos] - x;
    return diff * diff;
  };
  const int pos = static_cast<int>(std::lower_bound(sorted_value_.begin(), sorted_value_.end(), x) - sorted_value_.begin());
  int l = pos - 1, r = pos;
  double D = 0;
  for (int taken = 0; taken < k_; ++taken) {  // merge outwards by distance
    if (r >= n || (l >= 0 && dist(l) <= dist(r))) D = dist(l--);
    else D = dist(r++);
  }
  // [a, b): every point with distance <= D (contiguous in sorted order).
  int a = l + 1, b = r;
  while (a > 0 && dist(a - 1) <= D) --a;
  while (b < n && dist(b) <= D) ++b;
  const int nc = n_classes();
  std::fill(probs, probs + nc, 0.0);
  // Points exactly at D sit at the two ends of [a, b); the rest are nearer.
  int lo_end = a, hi_begin = b;  // boundary: [a, lo_end) and [hi_begin, b)
  while (lo_end < b && dist(lo_end) == D) ++lo_end;
  while (hi_begin > lo_end && dist(hi_begin - 1) == D) --hi_begin;
  int strict = 0;
  for (int p = lo_end; p < hi_begin; ++p, ++strict) probs[class_index_[sorted_index_[p]]] += 1.0;
  // Of the boundary points, the `free` lowest training indices (kept sorted).
  const int free = k_ - strict;
  std::array<int, kMaxK> low;
  int held = 0;
  auto offer = [&](int idx) {
    if (free <= 0 || (held == free && idx >= low[free - 1])) return;
    int q = held < free ? held++ : free - 1;
    while (q > 0 && low[q - 1] > idx) {
      low[q] = low[q - 1];
      --q;
    }
    low[q] = idx;
  };
  for (int p = a; p < lo_end; ++p) offer(sorted_index_[p]);
  for (int p = hi_begin; p < b; ++p) offer(sorted_index_[p]);
  for (int q = 0; q < held; ++q) probs[class_index_[low[q]]] += 1.0;
  for (int c = 0; c < nc; ++c) probs[c] /= k_;
}

void KnnClassifier::predict_proba(const double* x, double* probs) const {
  if (!sorted_value_.empty()) return predict_proba_1d(x[0], probs);
  // The k smallest (squared distance, training index) pairs, kept sorted:
  // among equal distances the earlier training point comes first.
  std::array<double, kMaxK> best_d;
  std::array<int, kMaxK> best_i;
  int filled = 0;
  const Eigen::Index d = xp_.cols();
  auto offer = [&](double s, int idx) {
    if (filled == k_ && !(s < best_d[k_ - 1] || (s == best_d[k_ - 1] && idx < best_i[k_ - 1]))) return;
    int pos = filled < k_ ? filled++ : k_ - 1;
    while (pos > 0 && (s < best_d[pos - 1] || (s == best_d[pos - 1] && idx < best_i[pos - 1]))) {
      best_d[pos] = best_d[pos - 1];
      best_i[pos] = best_i[pos - 1];
      --pos;
    }
    best_d[pos] = s;
    best_i[pos] = idx;
  };
  auto box_dist = [&](int node) { return box_distance2(&box_lo_(node, 0), &box_hi_(node, 0), x, d); };
  // Depth-first, nearer child first; a node whose box is farther than the
  // current k-th distance cannot hold a neighbour (equal: it may, by index).
  std::array<int, 64> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int ni = stack[--top];
    const KdNode& nd = nodes_[ni];
    if (filled == k_ && box_dist(ni) > best_d[k_ - 1]) continue;
    if (nd.left < 0) {
      for (int r = nd.begin; r < nd.end; ++r) {
        const double* row = xp_.data() + static_cast<Eigen::Index>(r) * d;
        double s = 0.0;
        for (Eigen::Index c = 0; c < d; ++c) {
          const double diff = row[c] - x[c];
          s += diff * diff;
        }
        offer(s, orig_[r]);
      }
      continue;
    }
    const double dl = box_dist(nd.left), dr = box_dist(nd.right);
    if (dl <= dr) {
      stack[top++] = nd.right;
      stack[top++] = nd.left;
    } else {
      stack[top++] = nd.left;
      stack[top++] = nd.right;
    }
  }
  const int nc = n_classes();
  std::fill(probs, probs + nc, 0.0);
  for (int j = 0; j < k_; ++j) probs[class_index_[best_i[j]]] += 1.0;
  for (int c = 0; c < nc; ++c) probs[c] /= k_;
}

int KnnClassifier::predict(const double* x) const {
  std::array<double, kMaxK> probs;
  if (n_classes() > kMaxK) {
    std::vector<double> p(n_classes());
    predict_proba(x, p.data());
    return classes_[std::max_element(p.begin(), p.end()) - p.begin()];
  }
  predict_proba(x, probs.data());
  return classes_[std::max_element(probs.begin(), probs.begin() + n_classes()) - probs.begin()];
}

// ---------------------------------------------------------------- SVC

SvcClassifier::SvcClassifier(SvcParams p, VectorIsa max_isa) : p_(std::move(p)) {
  const int nc = static_cast<int>(p_.classes.size());
  const int npair = nc * (nc - 1) / 2;
  if (nc < 2 || nc > kMaxClasses) throw InvalidArgument("SVC: needs 2.." + std::to_string(kMaxClasses) + " classes");
  if (static_cast<int>(p_.n_support.size()) != nc) throw InvalidArgument("SVC: n_support must have one entry per class");
  long total = 0;
  for (int n : p_.n_support) {
    if (n < 0) throw InvalidArgument("SVC: negative n_support");
    total += n;
  }
  if (total != p_.support_vectors.rows() || total == 0)
    throw InvalidArgument("SVC: n_support does not add up to the number of support vectors");
  if (p_.dual_coef.rows() != nc - 1 || p_.dual_coef.cols() != total)
    throw InvalidArgument("SVC: dual_coef must be (n_classes - 1) x n_support_vectors");
  if (static_cast<int>(p_.intercept.size()) != npair) throw InvalidArgument("SVC: intercept must have one value per class pair");
  if (!p_.prob_a.empty() || !p_.prob_b.empty()) {
    if (static_cast<int>(p_.prob_a.size()) != npair || static_cast<int>(p_.prob_b.size()) != npair)
      throw InvalidArgument("SVC: probA/probB must have one value per class pair");
  }
  if (!(p_.gamma > 0) || !std::isfinite(p_.gamma)) throw InvalidArgument("SVC: gamma must be finite and > 0");
  if (!p_.support_vectors.allFinite() || !p_.dual_coef.allFinite()) throw InvalidArgument("SVC: non-finite parameters");
  for (double v : p_.intercept)
    if (!std::isfinite(v)) throw InvalidArgument("SVC: non-finite intercept");
  for (size_t i = 0; i < p_.prob_a.size(); ++i)
    if (!std::isfinite(p_.prob_a[i]) || !std::isfinite(p_.prob_b[i])) throw InvalidArgument("SVC: non-finite probA/probB");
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
  for (Eigen::Index k = 0; k < padded; ++k) sv_t_.col(k) = p_.support_vectors.row(idx[std::min(k, nsv - 1)]).transpose();
  for (Eigen::Index k = 0; k < nsv; ++k) coef_t_.col(k) = p_.dual_coef.col(idx[k]);
  box_lo_.resize(nb, d);
  box_hi_.resize(nb, d);
  skip_dist2_.assign(nb, 0.0);
  for (Eigen::Index b = 0; b < nb; ++b) {
    const Eigen::Index s0 = b * kSvBlock;
    box_lo_.row(b) = sv_t_.middleCols(s0, kSvBlock).rowwise().minCoeff().transpose();
    box_hi_.row(b) = sv_t_.middleCols(s0, kSvBlock).rowwise().maxCoeff().transpose();
    // All terms of the block together stay below kSkipTerm (absolute, on the
    // decision values) when exp(-gamma d_min^2) sum|coef| < kSkipTerm, i.e.
    // d_min^2 > log(sum|coef| / kSkipTerm) / gamma.
    const double l1 = coef_t_.middleCols(s0, kSvBlock).cwiseAbs().sum();
    skip_dist2_[b] = l1 > kSkipTerm ? std::log(l1 / kSkipTerm) / p_.gamma : -1.0;
  }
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
  // build_blocks).
  auto far = [&](Eigen::Index b) { return box_distance2(&box_lo_(b, 0), &box_hi_(b, 0), x, d) > skip_dist2_[b]; };
  const Eigen::Index nb = nsv / kSvBlock;
  if (nc == 2 && kernels_.available()) {  // runs of kept blocks in one call
    const RbfSupport sv{sv_t_.data(), nsv, static_cast<int>(d)};
    for (Eigen::Index b = 0; b < nb;) {
      if (far(b)) {
        ++b;
        continue;
      }
      Eigen::Index e = b + 1;
      while (e < nb && !far(e)) ++e;
      dec[0] += kernels_.weighted_sum(sv, b * kSvBlock, e * kSvBlock, x, -p_.gamma, coef_t_.data());
      b = e;
    }
    dec[0] += p_.intercept[0];
    return;
  }
  alignas(64) std::array<double, kSvBlock> kv;
  for (Eigen::Index b = 0; b < nb; ++b) {
    if (far(b)) continue;
    const Eigen::Index s0 = b * kSvBlock;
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
  for (int q = 0; q < npair; ++q) dec[q] += p_.intercept[q];
}

double SvcClassifier::decision_function_binary(const double* x) const {
  if (n_classes() != 2) throw InvalidArgument("SVC: decision_function_binary needs two classes");
  double dec;
  decision_values(x, &dec);
  return -dec;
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

static double sigmoid_predict(double dec, double A, double B) {
  const double fApB = dec * A + B;
  return fApB >= 0 ? std::exp(-fApB) / (1.0 + std::exp(-fApB)) : 1.0 / (1.0 + std::exp(fApB));
}

// Pairwise coupling (Wu, Lin and Weng 2004, method 2) exactly as libsvm runs it.
static void multiclass_probability(int k, const double r[][SvcClassifier::kMaxClasses], double* p) {
  constexpr int M = SvcClassifier::kMaxClasses;
  double Q[M][M];
  double Qp[M];
  const int max_iter = std::max(100, k);
  const double eps = 0.005 / k;
  for (int t = 0; t < k; ++t) {
    p[t] = 1.0 / k;
    Q[t][t] = 0;
    for (int j = 0; j < t; ++j) {
      Q[t][t] += r[j][t] * r[j][t];
      Q[t][j] = Q[j][t];
    }
    for (int j = t + 1; j < k; ++j) {
      Q[t][t] += r[j][t] * r[j][t];
      Q[t][j] = -r[j][t] * r[t][j];
    }
  }
  for (int iter = 0; iter < max_iter; ++iter) {
    double pQp = 0;
    for (int t = 0; t < k; ++t) {
      Qp[t] = 0;
      for (int j = 0; j < k; ++j) Qp[t] += Q[t][j] * p[j];
      pQp += p[t] * Qp[t];
    }
    double max_error = 0;
    for (int t = 0; t < k; ++t) max_error = std::max(max_error, std::abs(Qp[t] - pQp));
    if (max_error < eps) break;
    for (int t = 0; t < k; ++t) {
      const double diff = (-Qp[t] + pQp) / Q[t][t];
      p[t] += diff;
      pQp = (pQp + diff * (diff * Q[t][t] + 2 * Qp[t])) / (1 + diff) / (1 + diff);
      for (int j = 0; j < k; ++j) {
        Qp[j] = (Qp[j] + diff * Q[t][j]) / (1 + diff);
        p[j] /= (1 + diff);
      }
    }
  }
}

void SvcClassifier::predict_proba(const double* x, double* probs) const {
  if (!has_probability()) throw InvalidArgument("SVC: model was trained without probability estimates");
  const int nc = n_classes();
  constexpr double kMinProb = 1e-7;
  std::array<double, kMaxClasses*(kMaxClasses - 1) / 2> dec;
  double r[kMaxClasses][kMaxClasses];
  decision_values(x, dec.data());
  int q = 0;
  for (int i = 0; i < nc; ++i)
    for (int j = i + 1; j < nc; ++j, ++q) {
      r[i][j] = std::min(std::max(sigmoid_predict(dec[q], p_.prob_a[q], p_.prob_b[q]), kMinProb), 1 - kMinProb);
      r[j][i] = 1 - r[i][j];
    }
  multiclass_probability(nc, r, probs);
}

// ---------------------------------------------------------------- variant helpers

int classifier_n_features(const Classifier& c) {
  return std::visit([](const auto& m) { return m.n_features(); }, c);
}
int classifier_n_classes(const Classifier& c) {
  return std::visit([](const auto& m) { return m.n_classes(); }, c);
}
const std::vector<int>& classifier_classes(const Classifier& c) {
  return std::visit([](const auto& m) -> const std::vector<int>& { return m.classes(); }, c);
}
void classifier_predict_proba(const Classifier& c, const double* x, double* probs) {
  std::visit([&](const auto& m) { m.predict_proba(x, probs); }, c);
}
int classifier_predict(const Classifier& c, const double* x) {
  return std::visit([&](const auto& m) { return m.predict(x); }, c);
}

double classifier_positive_score(const Classifier& c, const double* x, int positive_label) {
  const auto& cls = classifier_classes(c);
  const auto it = std::find(cls.begin(), cls.end(), positive_label);
  if (it == cls.end()) throw InvalidArgument("classifier has no class " + std::to_string(positive_label));
  const int nf = classifier_n_features(c);
  for (int i = 0; i < nf; ++i)
    if (!std::isfinite(x[i])) return std::numeric_limits<double>::quiet_NaN();
  std::array<double, 64> probs;
  if (cls.size() > probs.size()) throw InvalidArgument("classifier has too many classes for a score");
  classifier_predict_proba(c, x, probs.data());
  return probs[it - cls.begin()];
}

}  // namespace hri_intent
