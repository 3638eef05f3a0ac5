// Helpers shared by the binding files: numpy <-> Eigen without surprises.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include <string>

#include "hri_intent/classifiers.hpp"
#include "hri_intent/common.hpp"
#include "hri_intent/gesture.hpp"

namespace py = pybind11;

namespace hri_intent::bind {

// C-contiguous float64 view (converts other dtypes / layouts once, never per element).
using DArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline void require(bool ok, const std::string& msg) {
  if (!ok) throw InvalidArgument(msg);
}

/// Accept (d,) or (n, d); return n, check d.
inline py::ssize_t rows_of(const DArray& a, py::ssize_t d, const char* name) {
  if (a.ndim() == 1 && a.shape(0) == d) return 1;
  require(a.ndim() == 2 && a.shape(1) == d,
          std::string(name) + ": expected shape (" + std::to_string(d) + ",) or (n, " + std::to_string(d) +
              "), got ndim=" + std::to_string(a.ndim()) +
              (a.ndim() >= 1 ? " shape[-1]=" + std::to_string(a.shape(a.ndim() - 1)) : ""));
  return a.shape(0);
}

inline Vec3 vec3(const DArray& a, const char* name) {
  require(a.ndim() == 1 && a.shape(0) == 3, std::string(name) + ": expected a 3-vector");
  return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

inline Mat3 mat3(const DArray& a, const char* name) {
  require(a.ndim() == 2 && a.shape(0) == 3 && a.shape(1) == 3, std::string(name) + ": expected a 3x3 matrix");
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(a.data());
}

inline RowMatrixXd matrix(const DArray& a, const char* name) {
  require(a.ndim() == 2, std::string(name) + ": expected a 2-D array");
  return Eigen::Map<const RowMatrixXd>(a.data(), a.shape(0), a.shape(1));
}

/// For the benchmark hooks (HRI_INTENT_BENCH_HOOKS): median over `repeat` runs of the mean microseconds per
/// call of `number` calls of f, timed in C++ (no Python in the loop).
template <class F>
double bench_median_us(F&& f, int number, int repeat) {
  require(number >= 1 && repeat >= 1 && number <= 10000000 && repeat <= 1000, "bench: number / repeat out of range");
  f();  // warm-up
  std::vector<double> us;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < number; ++i) f();
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / number);
  }
  std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
  return us[us.size() / 2];
}

/// A finished gesture as a dict (model, start_s, end_s, log_likelihoods, margin, hmm_model, segments).
py::dict gesture_result_dict(const GestureResult& r);

/// A core KnnClassifier / SvcClassifier held by a Python object.
Classifier to_classifier(const py::object& o, const char* name);

void bind_config(py::module_& m);
void bind_geometry(py::module_& m);
void bind_classifiers(py::module_& m);
void bind_intent(py::module_& m);
void bind_gesture(py::module_& m);
void bind_pipeline(py::module_& m);

}  // namespace hri_intent::bind
