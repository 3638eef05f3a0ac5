// The KNN on a worked example.
#include <cmath>

#include "hri_intent/classifiers.hpp"
#include "harness.hpp"

using namespace hri_intent;
using hri_intent::test::throws;

static void test_knn_worked_example() {
  // 1-D points 0, 1, 2, 10, 11 with labels 0, 0, 1, 1, 1; query 1.6, k = 3:
  // neighbours 2 (0.4), 1 (0.6), 0 (1.6) -> votes 2/3 class 0, 1/3 class 1.
  RowMatrixXd X(5, 1);
  X << 0, 1, 2, 10, 11;
  const KnnClassifier knn(X, {0, 0, 1, 1, 1}, 3);
  double probs[2];
  const double q = 1.6;
  knn.predict_proba(&q, probs);
  CHECK_NEAR(probs[0], 2.0 / 3.0, 1e-15);
  CHECK_NEAR(probs[1], 1.0 / 3.0, 1e-15);
  CHECK(knn.predict(&q) == 0);
  CHECK(throws([&] { KnnClassifier(X, {0, 1}, 1); }));
}

int main() {
  test_knn_worked_example();
  return hri_intent::test::finish("test_classifiers");
}
