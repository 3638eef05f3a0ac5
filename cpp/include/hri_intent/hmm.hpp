// Discrete-emission hidden Markov models (thesis Sec. 3.4.2, "Gesture
// sequence classifier"): forward log-likelihood (scaled, underflow-free) and
// Viterbi (log space).
#pragma once

#include <vector>

#include "hri_intent/common.hpp"
#include "hri_intent/vector_kernels.hpp"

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
  friend class HmmBank;
};

/// Several HMMs over the same symbols scored together: log_likelihoods(obs)
/// equals each model's log_likelihood(obs) (up to rounding) at a fraction of
/// the cost, through the vectorised bank kernel (vector_kernels.hpp).
class HmmBank {
 public:
  /// @param max_isa the widest vector instructions to use if the CPU has them
  /// @throws InvalidArgument if `models` is empty or their symbol counts differ
  explicit HmmBank(const std::vector<DiscreteHmm>& models, VectorIsa max_isa = VectorIsa::Avx512);
  int n_models() const { return static_cast<int>(n_states_.size()); }
  int n_symbols() const { return n_symbols_; }
  /// out[m] = log P(obs | model m) for every model (n_models() values).
  /// No heap allocation for banks up to 16 models of 32 states.
  /// @throws InvalidArgument on an empty sequence or a symbol out of range
  void log_likelihoods(const int* obs, int T, double* out) const;

 private:
  HmmBankView view() const;  // built per call: a copied bank points into its own tables
  int width_ = 0, n_symbols_ = 0;
  std::vector<int> n_states_;
  std::vector<double> start_, trans_, emit_;
  HmmBankForward forward_;
};

}  // namespace hri_intent
