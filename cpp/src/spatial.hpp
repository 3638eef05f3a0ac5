// Internal helpers shared by the KNN tree and the SVC's support-vector blocks.
#pragma once

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "hri_intent/common.hpp"

namespace hri_intent::detail {

// The feature along which points idx[lo, hi) of X spread widest, and that spread.
template <class Index>
std::pair<Eigen::Index, double> widest_axis(const RowMatrixXd& X, const std::vector<Index>& idx, size_t lo, size_t hi) {
  Eigen::Index axis = 0;
  double widest = -1;
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    double mn = std::numeric_limits<double>::infinity(), mx = -mn;
    for (size_t i = lo; i < hi; ++i) {
      mn = std::min(mn, X(idx[i], c));
      mx = std::max(mx, X(idx[i], c));
    }
    if (mx - mn > widest) {
      widest = mx - mn;
      axis = c;
    }
  }
  return {axis, widest};
}

// Squared distance from x to the box [lo, hi] (0 inside), d features.
inline double box_distance2(const double* lo, const double* hi, const double* x, Eigen::Index d) {
  double s = 0.0;
  for (Eigen::Index c = 0; c < d; ++c) {
    const double gap = x[c] < lo[c] ? lo[c] - x[c] : (x[c] > hi[c] ? x[c] - hi[c] : 0.0);
    s += gap * gap;
  }
  return s;
}

}  // namespace hri_intent::detail
