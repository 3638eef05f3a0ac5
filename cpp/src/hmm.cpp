#include "hri_intent/hmm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hri_intent {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

double safe_log(double p) { return p > 0 ? std::log(p) : kNegInf; }

void check_rows(const RowMatrixXd& M, const char* name, bool allow_zero_rows) {
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    double s = 0;
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      const double v = M(r, c);
      if (!std::isfinite(v) || v < 0)
        throw InvalidArgument(std::string(name) + ": probabilities must be finite and >= 0");
      s += v;
    }
    if (!(std::abs(s - 1.0) < 1e-6 || (allow_zero_rows && s == 0.0)))
      throw InvalidArgument(std::string(name) + ": row " + std::to_string(r) + " sums to " + std::to_string(s) +
                            ", not 1");
  }
}
void check_observations(const int* obs, int T, int n_symbols) {
  if (T <= 0) throw InvalidArgument("HMM: empty observation sequence");
  for (int t = 0; t < T; ++t)
    if (obs[t] < 0 || obs[t] >= n_symbols)
      throw InvalidArgument("HMM: symbol " + std::to_string(obs[t]) + " outside 0.." + std::to_string(n_symbols - 1));
}
}  // namespace

DiscreteHmm::DiscreteHmm(const std::vector<double>& start, const RowMatrixXd& trans, const RowMatrixXd& emission) {
  const Eigen::Index S = static_cast<Eigen::Index>(start.size());
  if (S == 0) throw InvalidArgument("HMM: needs at least one state");
  if (trans.rows() != S || trans.cols() != S) throw InvalidArgument("HMM: transmat must be n_states x n_states");
  if (emission.rows() != S || emission.cols() == 0)
    throw InvalidArgument("HMM: emissionprob must be n_states x n_symbols");
  RowMatrixXd sp(1, S);
  for (Eigen::Index i = 0; i < S; ++i) sp(0, i) = start[i];
  check_rows(sp, "HMM startprob", false);
  check_rows(trans, "HMM transmat", true);
  check_rows(emission, "HMM emissionprob", true);
  log_start_.resize(S);
  for (Eigen::Index i = 0; i < S; ++i) log_start_[i] = safe_log(start[i]);
  log_trans_ = trans.unaryExpr([](double p) { return safe_log(p); });
  log_emit_ = emission.unaryExpr([](double p) { return safe_log(p); });
  start_ = start;
  trans_ = trans;
  emit_t_ = emission.transpose();
}

void DiscreteHmm::check(const int* obs, int T) const { check_observations(obs, T, n_symbols()); }

// The forward algorithm with per-step normalisation (Rabiner's scaling):
// alpha is kept as a distribution over states and log P(obs) is the sum of
// the logs of the normalisers, so nothing underflows however long the
// sequence, with no exp/log per transition (the log-space recursion needs
// S^2 of each per step). Small models use a stack buffer: no heap allocation.
double DiscreteHmm::log_likelihood(const int* obs, int T) const {
  check(obs, T);
  const int S = n_states();
  constexpr int kStack = 32;
  double stack_buf[2 * kStack];
  std::vector<double> heap_buf;
  double* buf = stack_buf;
  if (S > kStack) {
    heap_buf.resize(2 * static_cast<size_t>(S));
    buf = heap_buf.data();
  }
  double* alpha = buf;
  double* next = buf + S;
  // log P = sum of the logs of the normalisers; they are multiplied and the
  // log taken only when the product nears underflow (and at the end).
  double ll = 0.0, prod = 1.0;
  double c = 0.0;
  const double* e = emit_t_.data() + static_cast<Eigen::Index>(obs[0]) * S;
  for (int i = 0; i < S; ++i) c += (alpha[i] = start_[i] * e[i]);
  if (!(c > 0)) return kNegInf;
  prod = c;
  for (int i = 0; i < S; ++i) alpha[i] /= c;
  for (int t = 1; t < T; ++t) {
    e = emit_t_.data() + static_cast<Eigen::Index>(obs[t]) * S;
    // next_j = sum_i alpha_i P(i -> j), summed over i in order as a row
    // update (vectorises over j; the same arithmetic as a dot product per j).
    for (int j = 0; j < S; ++j) next[j] = 0.0;
    for (int i = 0; i < S; ++i) {
      const double a = alpha[i];
      const double* row = trans_.data() + static_cast<Eigen::Index>(i) * S;
      for (int j = 0; j < S; ++j) next[j] += a * row[j];
    }
    c = 0.0;
    for (int j = 0; j < S; ++j) c += (next[j] *= e[j]);
    if (!(c > 0)) return kNegInf;
    prod *= c;
    if (prod < 1e-200) {
      ll += std::log(prod);
      prod = 1.0;
    }
    const double inv = 1.0 / c;
    for (int j = 0; j < S; ++j) alpha[j] = next[j] * inv;
  }
  ll += std::log(prod);
  return ll;
}

double DiscreteHmm::viterbi(const int* obs, int T, int* path) const {
  check(obs, T);
  const int S = n_states();
  std::vector<double> delta(S), next(S);
  std::vector<int> back(static_cast<size_t>(T) * S, 0);
  for (int i = 0; i < S; ++i) delta[i] = log_start_[i] + log_emit_(i, obs[0]);
  for (int t = 1; t < T; ++t) {
    for (int j = 0; j < S; ++j) {
      int arg = 0;
      double best = kNegInf;
      for (int i = 0; i < S; ++i) {
        const double v = delta[i] + log_trans_(i, j);
        if (v > best) {
          best = v;
          arg = i;
        }
      }
      next[j] = best + log_emit_(j, obs[t]);
      back[static_cast<size_t>(t) * S + j] = arg;
    }
    delta.swap(next);
  }
  int s = 0;
  for (int i = 1; i < S; ++i)
    if (delta[i] > delta[s]) s = i;
  const double logp = delta[s];
  for (int t = T - 1; t >= 0; --t) {
    path[t] = s;
    if (t > 0) s = back[static_cast<size_t>(t) * S + s];
  }
  return logp;
}

HmmBank::HmmBank(const std::vector<DiscreteHmm>& models, VectorIsa max_isa) {
  if (models.empty()) throw InvalidArgument("HMM bank: needs at least one HMM");
  int s_max = 0;
  const int M = static_cast<int>(models.size()), K = models[0].n_symbols();
  for (const auto& h : models) {
    if (h.n_symbols() != K) throw InvalidArgument("HMM bank: all HMMs must have the same number of symbols");
    s_max = std::max(s_max, h.n_states());
  }
  const int w = (s_max + 7) / 8 * 8;  // the kernels take columns 8 at a time
  start_.assign(static_cast<size_t>(M) * w, 0.0);
  trans_.assign(static_cast<size_t>(M) * w * w, 0.0);
  emit_.assign(static_cast<size_t>(M) * K * w, 0.0);
  for (int m = 0; m < M; ++m) {
    const DiscreteHmm& h = models[m];
    const int S = h.n_states();
    n_states_.push_back(S);
    for (int i = 0; i < S; ++i) {
      start_[static_cast<size_t>(m) * w + i] = h.start_[i];
      for (int j = 0; j < S; ++j) trans_[(static_cast<size_t>(m) * w + i) * w + j] = h.trans_(i, j);
    }
    for (int k = 0; k < K; ++k)
      for (int i = 0; i < S; ++i) emit_[(static_cast<size_t>(m) * K + k) * w + i] = h.emit_t_(k, i);
  }
  width_ = w;
  n_symbols_ = K;
  forward_ = hmm_bank_forward(max_isa);
}

HmmBankView HmmBank::view() const {
  HmmBankView v;
  v.n_models = n_models();
  v.width = width_;
  v.n_symbols = n_symbols_;
  v.n_states = n_states_.data();
  v.start = start_.data();
  v.trans = trans_.data();
  v.emit = emit_.data();
  return v;
}

void HmmBank::log_likelihoods(const int* obs, int T, double* out) const {
  check_observations(obs, T, n_symbols_);
  constexpr size_t kStack = 17 * 32;
  const size_t need = static_cast<size_t>(n_models() + 1) * width_;
  alignas(64) double stack_buf[kStack];
  std::vector<double> heap_buf;
  double* scratch = stack_buf;
  if (need > kStack) {
    heap_buf.resize(need);
    scratch = heap_buf.data();
  }
  forward_(view(), obs, T, scratch, out);
}

}  // namespace hri_intent
