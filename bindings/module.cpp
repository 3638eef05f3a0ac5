// hri_intent._core: the one pybind11 module. Arrays are numpy float64,
// row-major (C order); other dtypes/layouts are converted once on entry.
#include "common.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++17/Eigen core of hri_intent (rotations, features, classifiers, fusion)";
  m.attr("__version__") = HRI_INTENT_VERSION;  // pyproject.toml's, via CMakeLists.txt
  py::register_exception<hri_intent::InvalidArgument>(m, "CoreValueError", PyExc_ValueError);
  hri_intent::bind::bind_config(m);
  hri_intent::bind::bind_geometry(m);
  hri_intent::bind::bind_classifiers(m);
  hri_intent::bind::bind_intent(m);
  hri_intent::bind::bind_gesture(m);
  hri_intent::bind::bind_pipeline(m);
}
