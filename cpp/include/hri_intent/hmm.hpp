// Discrete-emission hidden Markov models (thesis Sec. 3.4.2, "Gesture
// sequence classifier"): forward log-likelihood (scaled, underflow-free) and
// Viterbi (log space).
#pragma once

#include <vector>

#include "hri_intent/common.hpp"

namespace hri_intent {

/// A categorical HMM (hmmlearn's CategoricalHMM parameters). Probabilities may
/// contain exact zeros (log 0 = -inf is handled: a row of zeros is a state
/// that cannot be left, e.g. one hmmlearn left unvisited).
class DiscreteHmm {
 public:
  /// @param start (S), @param trans (S x S, rows sum to 1 or 0), @param emission (S x M, rows sum to 1)
  /// @throws InvalidArgument on shapes, negative / non-finite values or rows that do not sum to 1 (or 0)
  DiscreteHmm(const std::vector<double>& start, const RowMatrixXd& trans, const RowMatrixXd& emission);

  int n_states() const { return static_cast<int>(log_start_.size()); }
  int n_symbols() const { return static_cast<int>(log_emit_.cols()); }

  /// log P(obs | model) by the forward algorithm (hmmlearn `score`); -inf if impossible.
  /// @throws InvalidArgument on a symbol outside 0..n_symbols-1 or an empty sequence
  double log_likelihood(const int* obs, int T) const;
  /// Best state path and its log probability (hmmlearn `decode(algorithm="viterbi")`).
  double viterbi(const int* obs, int T, int* path) const;

 private:
  void check(const int* obs, int T) const;
  std::vector<double> log_start_;
  RowMatrixXd log_trans_, log_emit_;  // Viterbi (log space)
  std::vector<double> start_;
  RowMatrixXd trans_, emit_t_;        // forward (scaled, linear); emissions transposed: one row per symbol
};

}  // namespace hri_intent
