// Gesture kernels: smoothing, extrema, segments, discrete HMMs.
#include "common.hpp"
#include "hri_intent/hmm.hpp"
#include "hri_intent/signal.hpp"

namespace hri_intent::bind {

namespace {
std::vector<double> to_vec(const DArray& a, const char* name) {
  require(a.ndim() == 1, std::string(name) + ": expected a 1-D array");
  return std::vector<double>(a.data(), a.data() + a.shape(0));
}

std::vector<int> to_symbols(const py::array_t<long long, py::array::c_style | py::array::forcecast>& a) {
  require(a.ndim() == 1 || (a.ndim() == 2 && a.shape(1) == 1), "observations: expected shape (T,) or (T, 1)");
  std::vector<int> out(a.data(), a.data() + a.shape(0));
  return out;
}
}  // namespace

void bind_gesture(py::module_& m) {
  m.def("window_weights", [](const std::string& w, int n) { return window_weights(parse_window(w), n); },
        py::arg("window"), py::arg("n"));
  m.def("smooth_cookbook",
        [](const DArray& x, int n, const std::string& w) { return smooth_cookbook(to_vec(x, "x"), n, parse_window(w)); },
        py::arg("x"), py::arg("window_len"), py::arg("window") = "bartlett",
        "SciPy-cookbook smooth(): reflect-padded, normalised-window convolution (len(x) + n - 1 samples).");
  m.def("smooth_centered",
        [](const DArray& x, int n, const std::string& w) { return smooth_centered(to_vec(x, "x"), n, parse_window(w)); },
        py::arg("x"), py::arg("window_len"), py::arg("window") = "bartlett", "Smoothing aligned with x (len(x) samples).");
  m.def("local_maxima", [](const DArray& x) { return local_maxima(to_vec(x, "x")); }, py::arg("x"));
  m.def("local_minima", [](const DArray& x) { return local_minima(to_vec(x, "x")); }, py::arg("x"));
  m.def("segments_from_extrema", [](const DArray& x) { return segments_from_extrema(to_vec(x, "x")); }, py::arg("x"),
        "(start, end) frame pairs, one per local maximum, split at the deepest minimum between maxima.");

  py::class_<DiscreteHmm>(m, "DiscreteHmm", "Categorical HMM in log space (hmmlearn CategoricalHMM parameters)")
      .def(py::init([](const std::vector<double>& start, const DArray& trans, const DArray& emission) {
             return DiscreteHmm(start, matrix(trans, "transmat"), matrix(emission, "emissionprob"));
           }),
           py::arg("startprob"), py::arg("transmat"), py::arg("emissionprob"))
      .def_property_readonly("n_states", &DiscreteHmm::n_states)
      .def_property_readonly("n_symbols", &DiscreteHmm::n_symbols)
      .def("score",
           [](const DiscreteHmm& h, const py::array_t<long long, py::array::c_style | py::array::forcecast>& obs) {
             const std::vector<int> o = to_symbols(obs);
             return h.log_likelihood(o.data(), static_cast<int>(o.size()));
           },
           py::arg("obs"), "Forward log-likelihood (hmmlearn score).")
      .def("decode",
           [](const DiscreteHmm& h, const py::array_t<long long, py::array::c_style | py::array::forcecast>& obs) {
             const std::vector<int> o = to_symbols(obs);
             std::vector<int> path(o.size());
             const double lp = h.viterbi(o.data(), static_cast<int>(o.size()), path.data());
             return py::make_tuple(lp, py::array_t<int>(path.size(), path.data()));
           },
           py::arg("obs"), "(log probability of the best path, state path) (hmmlearn decode, viterbi).");
}

}  // namespace hri_intent::bind
