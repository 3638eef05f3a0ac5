// The C++ tests' shared harness: CHECK / CHECK_NEAR count failures instead of
// stopping, throws() says whether a call raised InvalidArgument, and
// finish() prints "<test>: ok|FAILED (n failures)" and gives the exit code.
// Each test_<topic>.cpp is its own executable (ctest runs them; no Python).
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>

#include "hri_intent/common.hpp"

namespace hri_intent::test {

inline int failures = 0;

inline bool throws(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument&) {
    return true;
  }
  return false;
}

inline int finish(const char* name) {
  std::printf("%s: %s (%d failures)\n", name, failures ? "FAILED" : "ok", failures);
  return failures ? 1 : 0;
}

}  // namespace hri_intent::test

#define CHECK(cond)                                               \
  do {                                                            \
    if (!(cond)) {                                                \
      std::printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      ++::hri_intent::test::failures;                             \
    }                                                             \
  } while (0)
#define CHECK_NEAR(a, b, tol) CHECK(std::abs((a) - (b)) <= (tol))
