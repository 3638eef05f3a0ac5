#include "hri_intent/classifiers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace hri_intent {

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
  if (X_.cols() == 1) {
    sorted_index_.resize(X_.rows());
    for (Eigen::Index i = 0; i < X_.rows(); ++i) sorted_index_[i] = static_cast<int>(i);
    std::stable_sort(sorted_index_.begin(), sorted_index_.end(), [&](int a, int b) { return X_(a, 0) < X_(b, 0); });
    sorted_value_.resize(X_.rows());
    for (Eigen::Index i = 0; i < X_.rows(); ++i) sorted_value_[i] = X_(sorted_index_[i], 0);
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
  // Keep the k best (squared distance, index) pairs sorted; strict '<' keeps
  // the earlier training point among equal distances.
  std::array<double, kMaxK> best_d;
  std::array<int, kMaxK> best_i;
  int filled = 0;
  const Eigen::Index n = X_.rows(), d = X_.cols();
  for (Eigen::Index r = 0; r < n; ++r) {
    const double* row = X_.data() + r * d;
    double s = 0.0;
    for (Eigen::Index c = 0; c < d; ++c) {
      const double diff = row[c] - x[c];
      s += diff * diff;
    }
    if (filled == k_ && !(s < best_d[k_ - 1])) continue;
    int pos = filled < k_ ? filled++ : k_ - 1;
    while (pos > 0 && s < best_d[pos - 1]) {
      best_d[pos] = best_d[pos - 1];
      best_i[pos] = best_i[pos - 1];
      --pos;
    }
    best_d[pos] = s;
    best_i[pos] = static_cast<int>(r);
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

SvcClassifier::SvcClassifier(SvcParams p) : p_(std::move(p)) {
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
  sv_class_.reserve(total);
  for (int c = 0; c < nc; ++c) sv_class_.insert(sv_class_.end(), p_.n_support[c], c);
}

static int pair_index(int i, int j, int nc) {  // i < j, libsvm order
  return i * nc - i * (i + 1) / 2 + (j - i - 1);
}

void SvcClassifier::decision_values(const double* x, double* dec) const {
  const int nc = n_classes();
  const int npair = nc * (nc - 1) / 2;
  for (int q = 0; q < npair; ++q) dec[q] = 0.0;
  const Eigen::Index nsv = p_.support_vectors.rows(), d = p_.support_vectors.cols();
  for (Eigen::Index s = 0; s < nsv; ++s) {
    const double* sv = p_.support_vectors.data() + s * d;
    double sum = 0.0;
    for (Eigen::Index c = 0; c < d; ++c) {
      const double diff = x[c] - sv[c];
      sum += diff * diff;
    }
    const double kv = std::exp(-p_.gamma * sum);
    const int ci = sv_class_[s];
    // libsvm layout: an SV of class i holds the coefficient of pair (i, j) in
    // row j - 1 when j > i and in row j when j < i.
    for (int j = 0; j < nc; ++j) {
      if (j == ci) continue;
      const double coef = j > ci ? p_.dual_coef(j - 1, s) : p_.dual_coef(j, s);
      dec[j > ci ? pair_index(ci, j, nc) : pair_index(j, ci, nc)] += coef * kv;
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
