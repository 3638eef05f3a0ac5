#include "hri_intent/svc_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace hri_intent {

SvcGrid::SvcGrid(const SvcClassifier& svc, double step) : svc_(svc), step_(step) {
  if (svc.n_classes() != 2 || svc.n_features() != kFeatures || !svc.has_probability())
    throw InvalidArgument("SvcGrid: needs a two-class SVC of 3 features with Platt probabilities");
  if (!(step > 0) || !std::isfinite(step)) throw InvalidArgument("SvcGrid: step must be finite and > 0");
  const SvcParams& p = svc.params();
  // feature-major, padded to whole kernel lanes with coefficient-0 copies of the last support vector
  const Eigen::Index nsv = p.support_vectors.rows();
  const Eigen::Index padded = (nsv + kRbfLanes - 1) / kRbfLanes * kRbfLanes;
  sv_t_.resize(kFeatures, padded);
  coef_ = Eigen::ArrayXd::Zero(padded);
  for (Eigen::Index i = 0; i < padded; ++i) sv_t_.col(i) = p.support_vectors.row(std::min(i, nsv - 1)).transpose();
  coef_.head(nsv) = p.dual_coef.row(0).transpose().array();
  for (auto* a : {&kv_, &w_, &w0_, &w1_, &w01_}) a->resize(padded);
  gamma_ = p.gamma;
  intercept_ = p.intercept[0];
  kernels_ = rbf_kernels(best_isa(svc.kernel_isa()));
  // Beyond `margin` from every support vector along one feature, |sum coef K| <= sum|coef| exp(-gamma margin^2).
  const double l1 = p.dual_coef.row(0).cwiseAbs().sum();
  const double margin = l1 > kFarDecision ? std::sqrt(std::log(l1 / kFarDecision) / p.gamma) : 0.0;
  double nodes = 1;
  for (int k = 0; k < kFeatures; ++k) {
    lo_[k] = p.support_vectors.col(k).minCoeff() - margin;
    const double span = p.support_vectors.col(k).maxCoeff() + margin - lo_[k];
    n_[k] = static_cast<long>(std::ceil(span / step)) + 2;  // + 2: every point inside has a whole cell
    nodes *= static_cast<double>(n_[k]);
  }
  if (nodes > static_cast<double>(kMaxNodes))
    throw InvalidArgument("SvcGrid: step " + std::to_string(step) + " needs " + std::to_string(nodes) +
                          " nodes (at most " + std::to_string(kMaxNodes) + ")");
  const long n = nodes_total();
  values_.reset(new float[n * kValuesPerNode]);      // pages are touched only where nodes are filled
  ready_.reset(new std::atomic<std::uint8_t>[n]());  // all 0
}

// Exact values at a node: with D = y - s_i, K_i = exp(-gamma |D|^2) factorises over the features, so
// d/dy_k K_i = -2 gamma D_k K_i and each subset S of derivatives multiplies by prod_{k in S} (-2 gamma D_k).
void SvcGrid::compute_node(long node) const {
  const long i2 = node % n_[2], i1 = (node / n_[2]) % n_[1], i0 = node / (n_[1] * n_[2]);
  const double y[kFeatures] = {lo_[0] + i0 * step_, lo_[1] + i1 * step_, lo_[2] + i2 * step_};
  const Eigen::Index n = sv_t_.cols();
  if (kernels_.available()) {
    kernels_.values(RbfSupport{sv_t_.data(), n, kFeatures}, 0, n, y, -gamma_, kv_.data());
  } else {
    kv_.setZero();
    for (int k = 0; k < kFeatures; ++k) kv_ += (sv_t_.row(k).transpose().array() - y[k]).square();
    kv_ = (kv_ * -gamma_).exp();
  }
  // d_k = y_k - s_k; the stored derivative factors are (-2 gamma step) d_k
  const double g = -2 * gamma_ * step_;
  const auto d0 = y[0] - sv_t_.row(0).transpose().array(), d1 = y[1] - sv_t_.row(1).transpose().array(),
             d2 = y[2] - sv_t_.row(2).transpose().array();
  w_ = coef_ * kv_;
  w0_ = w_ * d0;
  w1_ = w_ * d1;
  w01_ = w0_ * d1;
  const double sums[kValuesPerNode] = {w_.sum(),
                                       g * w0_.sum(),
                                       g * w1_.sum(),
                                       g * g * w01_.sum(),
                                       g * (w_ * d2).sum(),
                                       g * g * (w0_ * d2).sum(),
                                       g * g * (w1_ * d2).sum(),
                                       g * g * g * (w01_ * d2).sum()};
  float* out = values_.get() + node * kValuesPerNode;
  for (int s = 0; s < kValuesPerNode; ++s) out[s] = static_cast<float>(sums[s]);
}

double SvcGrid::decision_value(const double* x) const {
  long cell[kFeatures];
  // Per feature the cubic Hermite basis at t in [0, 1): w[k][c][0] weighs the value at corner c (0: the
  // cell's low node, 1: its high node), w[k][c][1] the derivative (times step) there.
  double w[kFeatures][2][2];
  for (int k = 0; k < kFeatures; ++k) {
    const double u = (x[k] - lo_[k]) / step_;
    if (!(u >= 0 && u < static_cast<double>(n_[k] - 1))) return intercept_;  // far from every support vector
    cell[k] = static_cast<long>(u);
    const double t = u - static_cast<double>(cell[k]), t2 = t * t, t3 = t2 * t;
    w[k][0][0] = 2 * t3 - 3 * t2 + 1;
    w[k][1][0] = -2 * t3 + 3 * t2;
    w[k][0][1] = t3 - 2 * t2 + t;
    w[k][1][1] = t3 - t2;
  }
  // the cell's 8 corner nodes: bit k of c set = the high node along feature k
  const long base = (cell[0] * n_[1] + cell[1]) * n_[2] + cell[2];
  long corner[8];
  bool filled = true;
  for (int c = 0; c < 8; ++c) {
    corner[c] = base + (c & 1) * n_[1] * n_[2] + ((c >> 1) & 1) * n_[2] + ((c >> 2) & 1);
    filled = filled && ready_[corner[c]].load(std::memory_order_acquire) != 0;
  }
  if (!filled) {
    const std::lock_guard<std::mutex> lock(fill_);
    for (const long node : corner) {
      if (ready_[node].load(std::memory_order_relaxed) != 0) continue;
      compute_node(node);
      ready_[node].store(1, std::memory_order_release);
      computed_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  double dec = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int c0 = c & 1, c1 = (c >> 1) & 1, c2 = (c >> 2) & 1;
    const float* v = values_.get() + corner[c] * kValuesPerNode;
    for (int s = 0; s < kValuesPerNode; ++s)
      dec += w[0][c0][s & 1] * w[1][c1][(s >> 1) & 1] * w[2][c2][(s >> 2) & 1] * static_cast<double>(v[s]);
  }
  return dec + intercept_;
}

void SvcGrid::predict_proba(const double* x, double* probs) const {
  const double dec = decision_value(x);
  svc_.proba_from_decision_values(&dec, probs);
}

}  // namespace hri_intent
