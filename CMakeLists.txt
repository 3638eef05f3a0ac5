cmake_minimum_required(VERSION 3.18...3.31)
project(hri_intent LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(HRI_INTENT_BUILD_PYTHON "Build the pybind11 module hri_intent._core" ON)
option(HRI_INTENT_BUILD_TESTS "Build the C++ unit tests" OFF)
# The SVM and HMM inner loops (cpp/src/vector_kernels.cpp) are compiled for
# AVX-512 and AVX2+FMA besides the baseline and picked at run time on x86-64,
# and for NEON on aarch64, so a plain build already uses the CPU's vector
# units. OFF keeps only the portable loops (to compare, or for a compiler
# without the intrinsics).
option(HRI_INTENT_VECTOR_KERNELS "Compile the AVX-512 / AVX2 / NEON kernels (chosen at run time)" ON)
# Off by default so that a wheel runs on any x86-64 / aarch64 CPU; on the
# robot's own computer -Ccmake.define.HRI_INTENT_NATIVE=ON lets the compiler
# use its vector units in the rest of the core as well (a few per cent).
option(HRI_INTENT_NATIVE "Optimise for the building machine's CPU (-march=native)" OFF)
# The `_bench_*` functions of hri_intent._core (C++-timed loops that
# benchmarks/ call) are not part of the API: off in the shipped wheel; the
# benchmarks need `pip install . -Ccmake.define.HRI_INTENT_BENCH_HOOKS=ON`.
option(HRI_INTENT_BENCH_HOOKS "Compile the _bench_* timing hooks into the Python module" OFF)
# AddressSanitizer + UndefinedBehaviorSanitizer for the core, the C++ tests
# and the Python module (tools/run_sanitized_tests.sh runs the suites).
option(HRI_INTENT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(HRI_INTENT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1 -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Eigen: the system copy (Debian libeigen3-dev) first, else the headers of the
# cmeel-eigen wheel that pyproject.toml lists as a build requirement.
find_package(Eigen3 3.3 CONFIG QUIET)
if(NOT Eigen3_FOUND)
  find_package(Python COMPONENTS Interpreter REQUIRED)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
      "import os, sys; print(next((os.path.join(p, 'cmeel.prefix') for p in sys.path if os.path.isdir(os.path.join(p, 'cmeel.prefix'))), ''))"
    OUTPUT_VARIABLE _cmeel_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
  # (pip's isolated build puts build requirements on sys.path, not in the venv.)
  find_package(Eigen3 3.3 CONFIG REQUIRED PATHS "${_cmeel_prefix}" NO_DEFAULT_PATH)
endif()
message(STATUS "Eigen3 ${Eigen3_VERSION} from ${Eigen3_DIR}")

# The core: pure C++17 + Eigen, no Python.
add_library(hri_intent_core STATIC
  cpp/src/rotation.cpp
  cpp/src/head_pose.cpp
  cpp/src/gaze.cpp
  cpp/src/posture.cpp
  cpp/src/knn.cpp
  cpp/src/svc.cpp
  cpp/src/svc_grid.cpp
  cpp/src/coupling.cpp
  cpp/src/classifiers.cpp
  cpp/src/vector_kernels.cpp
  cpp/src/intent.cpp
  cpp/src/signal.cpp
  cpp/src/hmm.cpp
  cpp/src/segment_angles.cpp
  cpp/src/landmark_filter.cpp
  cpp/src/greeting_cues.cpp
  cpp/src/gesture_classifier.cpp
  cpp/src/gesture_rules.cpp
  cpp/src/gesture_stream.cpp
  cpp/src/gesture_stream_cues.cpp
  cpp/src/pipeline.cpp)
target_include_directories(hri_intent_core PUBLIC cpp/include)
target_link_libraries(hri_intent_core PUBLIC Eigen3::Eigen)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(hri_intent_core PRIVATE -Wall -Wextra)
  if(NOT HRI_INTENT_VECTOR_KERNELS)
    target_compile_definitions(hri_intent_core PRIVATE HRI_INTENT_NO_VECTOR_KERNELS)
  endif()
  if(HRI_INTENT_NATIVE)
    target_compile_options(hri_intent_core PUBLIC -march=native)
  endif()
endif()

if(HRI_INTENT_BUILD_TESTS)
  enable_testing()
  # One executable per topic (cpp/tests/test_<topic>.cpp on harness.hpp).
  foreach(topic geometry classifiers intent vector_kernels hmm pipeline landmark_filter greeting_cues gesture_classifier gesture_stream)
    add_executable(test_${topic} cpp/tests/test_${topic}.cpp)
    target_link_libraries(test_${topic} PRIVATE hri_intent_core)
    add_test(NAME test_${topic} COMMAND test_${topic})
  endforeach()
endif()

if(HRI_INTENT_BUILD_PYTHON)
  find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  # The version lives only in pyproject.toml; scikit-build-core passes it in
  # (a plain CMake build of the module has none: "0+unknown").
  if(NOT DEFINED SKBUILD_PROJECT_VERSION)
    set(SKBUILD_PROJECT_VERSION "0+unknown")
  endif()
  pybind11_add_module(_core MODULE bindings/module.cpp bindings/bind_config.cpp bindings/bind_geometry.cpp
  bindings/bind_classifiers.cpp bindings/bind_intent.cpp bindings/bind_gesture.cpp bindings/bind_pipeline.cpp)
  target_link_libraries(_core PRIVATE hri_intent_core)
  target_compile_definitions(_core PRIVATE HRI_INTENT_VERSION="${SKBUILD_PROJECT_VERSION}")
  if(HRI_INTENT_BENCH_HOOKS)
    target_compile_definitions(_core PRIVATE HRI_INTENT_BENCH_HOOKS)
  endif()
  install(TARGETS _core DESTINATION hri_intent)
endif()
