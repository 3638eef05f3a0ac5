#include "hri_intent/knn.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <utility>

#include "spatial.hpp"

namespace hri_intent {

using detail::box_distance2;
using detail::widest_axis;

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
  const int pos =
      static_cast<int>(std::lower_bound(sorted_value_.begin(), sorted_value_.end(), x) - sorted_value_.begin());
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

}  // namespace hri_intent
