// From an SVC's one-vs-one pair decision values to per-class values, as
// libsvm / scikit-learn compute them.
#pragma once

namespace hri_intent {

/// The most classes the coupling (and SvcClassifier) takes: its work arrays are fixed-size.
constexpr int kMaxCoupledClasses = 16;

/// Platt's sigmoid 1 / (1 + exp(A dec + B)): the probability of the pair's
/// first class given its decision value (libsvm's sigmoid_predict, no overflow).
double platt_probability(double dec, double A, double B);

/// Pairwise coupling (Wu, Lin and Weng 2004, method 2) exactly as libsvm runs
/// it: r[i][j] = P(class i | class i or j) for i != j, k <= kMaxCoupledClasses;
/// p receives the k class probabilities.
void pairwise_coupling(int k, const double r[][kMaxCoupledClasses], double* p);

}  // namespace hri_intent
