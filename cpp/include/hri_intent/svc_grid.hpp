// A two-class RBF SVC of three features read from a table: its decision
// function sampled on a regular grid, with the exact partial derivatives, and
// interpolated by tricubic Hermite polynomials (C1 across cells). The head-pose
// model scores every face of every frame; this turns its few thousand kernel
// terms into one cell's 64 table values.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "hri_intent/svc.hpp"

namespace hri_intent {

class SvcGrid {
 public:
  static constexpr int kFeatures = 3;
  /// Grid nodes lie from each feature's support-vector range widened by the
  /// distance beyond which all the kernel terms together are below
  /// kFarDecision; outside the grid the decision value is the intercept.
  static constexpr double kFarDecision = 1e-9;
  /// @param step the node spacing, in the features' unit (> 0)
  /// @throws InvalidArgument unless `svc` has two classes, kFeatures features
  ///   and Platt probabilities, or if the grid would exceed kMaxNodes nodes
  SvcGrid(const SvcClassifier& svc, double step);
  static constexpr long kMaxNodes = 1L << 24;

  /// The decision value libsvm computes (SvcClassifier::decision_values), interpolated.
  double decision_value(const double* x) const;
  /// SvcClassifier::predict_proba from the interpolated decision value.
  void predict_proba(const double* x, double* probs) const;
  double step() const { return step_; }
  /// Nodes computed so far (nodes are computed the first time a cell around them is read).
  long nodes_computed() const { return computed_.load(std::memory_order_relaxed); }
  long nodes_total() const { return n_[0] * n_[1] * n_[2]; }

 private:
  // Per node: the decision value and its partial derivatives times step^|S|
  // for each subset S of the features (bit k set: d/dx_k), 8 floats.
  static constexpr int kValuesPerNode = 1 << kFeatures;
  void compute_node(long node) const;
  SvcClassifier svc_;
  double step_;
  RowMatrixXd sv_t_;     // support vectors feature-major (kFeatures x padded to kRbfLanes)
  Eigen::ArrayXd coef_;  // their coefficients (libsvm's; 0 on the padding)
  double gamma_, intercept_;
  RbfKernels kernels_;
  mutable Eigen::ArrayXd kv_, w_, w0_, w1_, w01_;  // compute_node's work arrays (under fill_)
  double lo_[kFeatures];
  long n_[kFeatures];
  // Nodes are filled on first use (the features a camera sees cover a small
  // part of the grid): values behind a ready flag, written under the mutex and
  // published with release order, so readers on other threads see them whole.
  std::unique_ptr<float[]> values_;
  std::unique_ptr<std::atomic<std::uint8_t>[]> ready_;
  mutable std::mutex fill_;
  mutable std::atomic<long> computed_{0};
};

}  // namespace hri_intent
