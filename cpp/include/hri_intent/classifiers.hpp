// Inference for classifiers trained in Python (scikit-learn) and loaded into
// the core: KNN with uniform votes and RBF SVC with Platt probabilities, both
// reproducing scikit-learn's outputs. No allocation per prediction.
#pragma once

#include <variant>
#include <vector>

#include "hri_intent/common.hpp"
#include "hri_intent/vector_kernels.hpp"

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

/// libsvm / sklearn SVC with the RBF kernel, one-vs-one, Platt scaling.
/// Parameters are libsvm's internal ones: for class pair p = (i < j) the
/// decision value is sum_s coef(s, p) exp(-gamma |x - s|^2) + intercept[p]
/// (sklearn: `_dual_coef_`, `_intercept_`, i.e. the public `dual_coef_` and
/// `intercept_` negated for two classes).
struct SvcParams {
  RowMatrixXd support_vectors;  // (n_sv x d), grouped by class in classes order
  std::vector<int> n_support;   // per class
  RowMatrixXd dual_coef;        // (n_classes - 1) x n_sv
  std::vector<double> intercept;  // n_classes (n_classes - 1) / 2
  std::vector<double> prob_a, prob_b;  // Platt parameters per pair (empty: no probabilities)
  std::vector<int> classes;
  double gamma = 0.0;
};

class SvcClassifier {
 public:
  static constexpr int kMaxClasses = 16;
  /// @param max_isa the widest vector kernels to use if the CPU has them
  ///   (Portable: the Eigen loop everywhere; tests compare the two)
  /// @throws InvalidArgument on inconsistent shapes, non-finite values or gamma <= 0
  explicit SvcClassifier(SvcParams params, VectorIsa max_isa = VectorIsa::Avx512);

  int n_features() const { return static_cast<int>(p_.support_vectors.cols()); }
  int n_classes() const { return static_cast<int>(p_.classes.size()); }
  const std::vector<int>& classes() const { return p_.classes; }
  bool has_probability() const { return !p_.prob_a.empty(); }
  /// The kernel set the predictions use.
  VectorIsa kernel_isa() const { return kernels_.isa; }
  /// How decision values are computed: "series" (1-D expansion), else the
  /// kernel set's name ("avx512f", "avx2+fma", "portable").
  const char* evaluation() const { return taylor_.empty() ? isa_name(kernels_.isa) : "series"; }
  /// libsvm one-vs-one decision values, n_classes (n_classes - 1) / 2 of them.
  void decision_values(const double* x, double* dec) const;
  /// sklearn's decision_function for two classes (= -libsvm value; > 0 means classes()[1]).
  double decision_function_binary(const double* x) const;
  /// sklearn's predict (libsvm voting).
  int predict(const double* x) const;
  /// sklearn's predict_proba (libsvm pairwise coupling).
  /// @throws InvalidArgument if the model was trained without probability=True
  void predict_proba(const double* x, double* probs) const;

 private:
  static constexpr int kSvBlock = 32;     // a multiple of kRbfLanes
  static constexpr double kSkipTerm = 1e-15;
  void build_blocks();
  void build_expansion();
  void block_kernel_values(Eigen::Index s0, const double* x, double* kv) const;
  SvcParams p_;
  // Evaluation layout: support vectors in k-d leaf order, transposed (d x n_sv
  // padded to whole blocks, one contiguous row per feature), their
  // coefficients and classes likewise, and per block of kSvBlock the bounding
  // box (n_blocks x d) and the squared distance beyond which the whole block
  // is negligible.
  std::vector<int> sv_class_;  // class index of each support vector, evaluation order
  RowMatrixXd sv_t_, coef_t_, box_lo_, box_hi_;
  std::vector<double> skip_dist2_;
  RbfKernels kernels_;
  // 1-D two-class models: the decision function's series around a centre
  // (build_expansion; empty when it does not apply), highest power first.
  std::vector<double> taylor_;
  double taylor_centre_ = 0.0, taylor_far_ = 0.0;
};

/// Any classifier of the thesis's model selection.
using Classifier = std::variant<KnnClassifier, SvcClassifier>;

int classifier_n_features(const Classifier& c);
int classifier_n_classes(const Classifier& c);
const std::vector<int>& classifier_classes(const Classifier& c);
void classifier_predict_proba(const Classifier& c, const double* x, double* probs);
int classifier_predict(const Classifier& c, const double* x);
/// Probability of the label `positive_label` (the modality score in [0, 1]).
/// NaN if x is not finite. @throws InvalidArgument if the label is not a class.
double classifier_positive_score(const Classifier& c, const double* x, int positive_label = 1);

/// 1-D Bayes-risk threshold (thesis Sec. 3.3.2): `positive_below` says the
/// positive class lies at values <= threshold (gaze distance) or >= (fused score).
struct BayesThreshold {
  double threshold;
  bool positive_below;
  bool classify(double v) const { return positive_below ? v <= threshold : v >= threshold; }
};

}  // namespace hri_intent
