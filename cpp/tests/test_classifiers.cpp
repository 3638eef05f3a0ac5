// The KNN and the one-vs-rest decision values on worked examples.
#include <cmath>

#include "harness.hpp"
#include "hri_intent/classifiers.hpp"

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

// scikit-learn's one-vs-rest values from pair values, by hand: 3 classes,
// pairs (0,1) (0,2) (1,2) with values 0.5, -1, 2 -> one vote each; summed
// confidences -0.5, 1.5, -1 -> 1 + s / (3 (|s| + 1)).
static void test_ovr_decision_values_worked_example() {
  const double dec[3] = {0.5, -1.0, 2.0};
  double ovr[3];
  ovr_decision_values(3, dec, ovr);
  CHECK_NEAR(ovr[0], 1.0 - 0.5 / 4.5, 1e-15);
  CHECK_NEAR(ovr[1], 1.0 + 1.5 / 7.5, 1e-15);
  CHECK_NEAR(ovr[2], 1.0 - 1.0 / 6.0, 1e-15);
  const double tie[1] = {0.0};  // dec exactly 0 votes for the first class (sklearn's dec < 0 test)
  double two[2];
  ovr_decision_values(2, tie, two);
  CHECK(two[0] == 1.0 && two[1] == 0.0);
}

int main() {
  test_knn_worked_example();
  test_ovr_decision_values_worked_example();
  return hri_intent::test::finish("test_classifiers");
}
