#include "hri_intent/coupling.hpp"

#include <algorithm>
#include <cmath>

namespace hri_intent {

double platt_probability(double dec, double A, double B) {
  const double fApB = dec * A + B;
  return fApB >= 0 ? std::exp(-fApB) / (1.0 + std::exp(-fApB)) : 1.0 / (1.0 + std::exp(fApB));
}

// Pairwise coupling (Wu, Lin and Weng 2004, method 2) exactly as libsvm runs it.
void pairwise_coupling(int k, const double r[][kMaxCoupledClasses], double* p) {
  constexpr int M = kMaxCoupledClasses;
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

void ovr_decision_values(int k, const double* dec, double* ovr) {
  double votes[kMaxCoupledClasses] = {}, confidence[kMaxCoupledClasses] = {};
  int q = 0;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j, ++q) {
      confidence[i] += dec[q];  // sklearn: -= (-dec)
      confidence[j] -= dec[q];
      votes[dec[q] < 0 ? j : i] += 1;
    }
  for (int c = 0; c < k; ++c) ovr[c] = votes[c] + confidence[c] / (3 * (std::abs(confidence[c]) + 1));
}

}  // namespace hri_intent
