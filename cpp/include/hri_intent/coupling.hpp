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

/// scikit-learn's one-vs-rest decision values from the k (k - 1) / 2 pair
/// values dec (libsvm order; dec > 0 favours the pair's first class), as
/// sklearn.utils.multiclass._ovr_decision_function on SVC's: per class its
/// votes plus its summed confidences s squashed to s / (3 (|s| + 1)), which
/// stays inside (-1/3, 1/3) so that it only breaks ties between equal votes.
/// A pair with dec exactly 0 votes for its first class (sklearn's test is
/// dec < 0 for the second; libsvm's predict gives such a tie to the second).
void ovr_decision_values(int k, const double* dec, double* ovr);

}  // namespace hri_intent
