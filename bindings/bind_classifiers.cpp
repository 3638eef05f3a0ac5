// KNN / SVC inference; batch calls release the GIL.
#include <cmath>

#include "common.hpp"
#include "hri_intent/classifiers.hpp"

namespace hri_intent::bind {

namespace {

template <typename C>
py::array_t<double> proba_batch(const C& c, const DArray& X) {
  const py::ssize_t n = rows_of(X, c.n_features(), "X");
  py::array_t<double> out({n, py::ssize_t(c.n_classes())});
  const double* x = X.data();
  double* o = out.mutable_data();
  const int d = c.n_features(), k = c.n_classes();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) c.predict_proba(x + i * d, o + i * k);
  }
  return out;
}

template <typename C>
py::array_t<int> predict_batch(const C& c, const DArray& X) {
  const py::ssize_t n = rows_of(X, c.n_features(), "X");
  py::array_t<int> out(n);
  const double* x = X.data();
  int* o = out.mutable_data();
  const int d = c.n_features();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) o[i] = c.predict(x + i * d);
  }
  return out;
}

DecisionShape parse_decision_shape(const std::string& s) {
  if (s == "ovr") return DecisionShape::Ovr;
  if (s == "ovo") return DecisionShape::Ovo;
  throw InvalidArgument("decision_function_shape must be 'ovr' or 'ovo', got '" + s + "'");
}

}  // namespace

Classifier to_classifier(const py::object& o, const char* name) {
  if (py::isinstance<KnnClassifier>(o)) return o.cast<KnnClassifier>();
  if (py::isinstance<SvcClassifier>(o)) return o.cast<SvcClassifier>();
  throw InvalidArgument(std::string(name) + " must be a KnnClassifier or SvcClassifier");
}

void bind_classifiers(py::module_& m) {
  py::class_<BayesThreshold>(m, "BayesThreshold", "1-D Bayes-risk threshold: positive at <= (or >=) threshold")
      .def(py::init([](double t, bool below) {
             require(std::isfinite(t), "threshold must be finite");
             return BayesThreshold{t, below};
           }),
           py::arg("threshold"), py::arg("positive_below"))
      .def_readonly("threshold", &BayesThreshold::threshold)
      .def_readonly("positive_below", &BayesThreshold::positive_below)
      .def(
          "classify",
          [](const BayesThreshold& b, const DArray& v) {
            py::array_t<bool> out(v.size());
            for (py::ssize_t i = 0; i < v.size(); ++i) out.mutable_data()[i] = b.classify(v.data()[i]);
            return out;
          },
          py::arg("values"));

  py::class_<KnnClassifier>(m, "KnnClassifier", "k-NN, uniform votes, identical to sklearn's KNeighborsClassifier")
      .def(py::init(
               [](const DArray& X, const std::vector<int>& y, int k) { return KnnClassifier(matrix(X, "X"), y, k); }),
           py::arg("X"), py::arg("labels"), py::arg("k"))
      .def_property_readonly("n_features", &KnnClassifier::n_features)
      .def_property_readonly("k", &KnnClassifier::k)
      .def_property_readonly("classes", &KnnClassifier::classes)
      .def("predict_proba", &proba_batch<KnnClassifier>, py::arg("X"))
      .def("predict", &predict_batch<KnnClassifier>, py::arg("X"));

  m.def(
      "vector_isa", [] { return std::string(isa_name(best_isa())); },
      "The vector instructions the SVM and HMM kernels use on this CPU: 'avx512f', 'avx2+fma', 'neon' or 'portable'.");
  py::class_<SvcClassifier>(m, "SvcClassifier", "RBF SVC (libsvm one-vs-one, Platt), identical to sklearn's SVC")
      .def(py::init([](const DArray& sv, const std::vector<int>& n_support, const DArray& dual_coef,
                       const std::vector<double>& intercept, const std::vector<double>& prob_a,
                       const std::vector<double>& prob_b, const std::vector<int>& classes, double gamma,
                       const std::string& decision_function_shape) {
             SvcParams p;
             p.support_vectors = matrix(sv, "support_vectors");
             p.n_support = n_support;
             p.dual_coef = matrix(dual_coef, "dual_coef");
             p.intercept = intercept;
             p.prob_a = prob_a;
             p.prob_b = prob_b;
             p.classes = classes;
             p.gamma = gamma;
             p.decision_function_shape = parse_decision_shape(decision_function_shape);
             return SvcClassifier(std::move(p));
           }),
           py::arg("support_vectors"), py::arg("n_support"), py::arg("dual_coef"), py::arg("intercept"),
           py::arg("prob_a"), py::arg("prob_b"), py::arg("classes"), py::arg("gamma"),
           py::arg("decision_function_shape") = "ovr",
           "Parameters in libsvm's internal convention (sklearn's _dual_coef_ / _intercept_); "
           "decision_function_shape as sklearn's SVC ('ovr' or 'ovo', used for three or more classes).")
      .def_property_readonly("n_features", &SvcClassifier::n_features)
      .def_property_readonly("classes", &SvcClassifier::classes)
      .def_property_readonly("has_probability", &SvcClassifier::has_probability)
      .def_property_readonly(
          "decision_function_shape",
          [](const SvcClassifier& c) { return c.decision_function_shape() == DecisionShape::Ovr ? "ovr" : "ovo"; })
      .def_property_readonly("evaluation", &SvcClassifier::evaluation,
                             "How decision values are computed: 'series' (1-D models whose kernel is smooth "
                             "over the support vectors), else the vector kernels in use")
      .def("predict_proba", &proba_batch<SvcClassifier>, py::arg("X"))
      .def("predict", &predict_batch<SvcClassifier>, py::arg("X"))
      .def(
          "decision_function",
          [](const SvcClassifier& c, const DArray& X) {
            const py::ssize_t n = rows_of(X, c.n_features(), "X");
            const int w = c.decision_function_width(), d = c.n_features();
            // As sklearn: (n,) for two classes, else (n, n_classes) "ovr" or (n, n_pairs) "ovo".
            py::array_t<double> out =
                c.n_classes() == 2 ? py::array_t<double>(n) : py::array_t<double>({n, py::ssize_t(w)});
            double* o = out.mutable_data();
            const double* x = X.data();
            py::gil_scoped_release release;
            for (py::ssize_t i = 0; i < n; ++i) c.decision_function(x + i * d, o + i * w);
            return out;
          },
          py::arg("X"), "sklearn's SVC.decision_function in this model's decision_function_shape.");
}

}  // namespace hri_intent::bind
