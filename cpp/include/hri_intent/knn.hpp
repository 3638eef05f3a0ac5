// k-nearest-neighbour inference for a classifier trained in Python, with
// scikit-learn's outputs. No allocation per prediction.
#pragma once

#include <vector>

#include "hri_intent/common.hpp"

namespace hri_intent {

/// k-nearest neighbours, Euclidean, uniform weights: predict_proba = vote
/// fractions, predict = the most voted class (ties -> the smaller class),
/// like sklearn's KNeighborsClassifier. Among training points at the same
/// distance the one with the lower training index is taken first.
class KnnClassifier {
 public:
  static constexpr int kMaxK = 64;
  /// @param X training points (n x d), @param labels n integer labels, @param k 1..min(n, 64)
  /// @throws InvalidArgument on empty/non-finite X, size mismatch or k out of range
  KnnClassifier(RowMatrixXd X, const std::vector<int>& labels, int k);

  int n_features() const { return static_cast<int>(X_.cols()); }
  int n_classes() const { return static_cast<int>(classes_.size()); }
  int k() const { return k_; }
  const std::vector<int>& classes() const { return classes_; }
  /// `probs` receives n_classes() values (order of classes()).
  void predict_proba(const double* x, double* probs) const;
  int predict(const double* x) const;

 private:
  void predict_proba_1d(double x, double* probs) const;
  void build_tree();
  RowMatrixXd X_;
  // Multi-dimensional queries: a k-d tree over the training points (leaves of
  // kLeaf points, rows of xp_ in leaf order, orig_ = their training index),
  // searched for the k smallest (distance, training index): the same
  // neighbours as the brute-force scan in index order, ties included.
  static constexpr int kLeaf = 8;
  struct KdNode {
    int begin, end;    // rows of xp_
    int left, right;   // children (-1: leaf)
  };
  RowMatrixXd xp_;                 // training points in leaf order
  std::vector<int> orig_;          // leaf order -> training index
  std::vector<KdNode> nodes_;
  RowMatrixXd box_lo_, box_hi_;    // per node bounding box (n_nodes x d)
  std::vector<int> class_index_;  // per training point, index into classes_
  std::vector<int> classes_;      // sorted unique labels
  int k_;
  // 1-D fast path: training values sorted by (value, index), O(log n + k) per query.
  std::vector<double> sorted_value_;
  std::vector<int> sorted_index_;
};

}  // namespace hri_intent
