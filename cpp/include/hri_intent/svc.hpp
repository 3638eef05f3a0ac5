// RBF SVC inference for a classifier trained in Python (scikit-learn's SVC):
// libsvm's one-vs-one decision values, votes and Platt probabilities, with
// scikit-learn's outputs. No allocation per prediction.
#pragma once

#include <vector>

#include "hri_intent/common.hpp"
#include "hri_intent/coupling.hpp"
#include "hri_intent/vector_kernels.hpp"

namespace hri_intent {

/// libsvm / sklearn SVC with the RBF kernel, one-vs-one, Platt scaling.
/// Parameters are libsvm's internal ones: for class pair p = (i < j) the
/// decision value is sum_s coef(s, p) exp(-gamma |x - s|^2) + intercept[p]
/// (sklearn: `_dual_coef_`, `_intercept_`, i.e. the public `dual_coef_` and
/// `intercept_` negated for two classes).
/// What decision_function gives for three or more classes (scikit-learn's
/// decision_function_shape): per class one-vs-rest values, or libsvm's pair values.
enum class DecisionShape { Ovr, Ovo };

struct SvcParams {
  RowMatrixXd support_vectors;  // (n_sv x d), grouped by class in classes order
  std::vector<int> n_support;   // per class
  RowMatrixXd dual_coef;        // (n_classes - 1) x n_sv
  std::vector<double> intercept;  // n_classes (n_classes - 1) / 2
  std::vector<double> prob_a, prob_b;  // Platt parameters per pair (empty: no probabilities)
  std::vector<int> classes;
  double gamma = 0.0;
  DecisionShape decision_function_shape = DecisionShape::Ovr;  // sklearn's default
};

class SvcClassifier {
 public:
  static constexpr int kMaxClasses = kMaxCoupledClasses;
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
  /// sklearn's decision_function with decision_function_shape="ovr" for
  /// three or more classes: n_classes values (ovr_decision_values, coupling.hpp).
  void decision_function_ovr(const double* x, double* ovr) const;
  DecisionShape decision_function_shape() const { return p_.decision_function_shape; }
  /// How many values decision_function writes: 1 for two classes, else
  /// n_classes ("ovr") or n_classes (n_classes - 1) / 2 ("ovo").
  int decision_function_width() const;
  /// sklearn's decision_function in this model's decision_function_shape.
  void decision_function(const double* x, double* out) const;
  /// sklearn's predict (libsvm voting).
  int predict(const double* x) const;
  /// sklearn's predict_proba (libsvm pairwise coupling).
  /// @throws InvalidArgument if the model was trained without probability=True
  void predict_proba(const double* x, double* probs) const;
  /// predict_proba from libsvm's pair decision values `dec` (as decision_values gives them).
  void proba_from_decision_values(const double* dec, double* probs) const;
  /// The parameters as given (support vectors in their original order).
  const SvcParams& params() const { return p_; }

 private:
  static constexpr int kSvBlock = 32;     // a multiple of kRbfLanes
  static constexpr double kSkipTerm = 1e-15;
  static constexpr int kFarChunk = 64;  // blocks whose skip test is done at once
  void build_blocks();
  void far_blocks(const double* x, Eigen::Index b0, int n, bool* far) const;
  bool near_every_block(const double* x) const;
  void build_expansion();
  void block_kernel_values(Eigen::Index s0, const double* x, double* kv) const;
  SvcParams p_;
  // Evaluation layout: support vectors in k-d leaf order, transposed (d x n_sv
  // padded to whole blocks, one contiguous row per feature), their
  // coefficients and classes likewise, and per block of kSvBlock the bounding
  // box (d x n_blocks, feature-major like the support vectors) and the squared
  // distance beyond which the whole block is negligible.
  std::vector<int> sv_class_;  // class index of each support vector, evaluation order
  RowMatrixXd sv_t_, coef_t_, box_lo_, box_hi_;
  std::vector<double> skip_dist2_;
  // The support vectors' mean and the squared radius around it within which
  // no block is far (-1: none).
  Eigen::VectorXd centre_;
  double near_radius2_ = -1.0;
  RbfKernels kernels_;
  // 1-D two-class models: the decision function's series around a centre
  // (build_expansion; empty when it does not apply), highest power first.
  std::vector<double> taylor_;
  double taylor_centre_ = 0.0, taylor_far_ = 0.0;
};

}  // namespace hri_intent
