// The KNN and the one-vs-rest decision values on worked examples.
#include <cmath>
#include <random>

#include "harness.hpp"
#include "hri_intent/classifiers.hpp"
#include "hri_intent/svc_grid.hpp"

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

static SvcParams two_class_svc(const RowMatrixXd& sv, const Eigen::RowVectorXd& coef, double gamma) {
  SvcParams p;
  p.support_vectors = sv;
  p.n_support = {static_cast<int>(sv.rows()) / 2, static_cast<int>(sv.rows() - sv.rows() / 2)};
  p.dual_coef = coef;
  p.intercept = {0.3};
  p.prob_a = {-2.0};
  p.prob_b = {0.1};
  p.classes = {0, 1};
  p.gamma = gamma;
  return p;
}

// One support vector: dec(x) = c exp(-gamma |x - s|^2) + b, known everywhere. At the nodes the table holds
// it exactly (up to float storage); between them the tricubic Hermite error of a Gaussian of gamma = 2 at
// step 0.05 is at most about 3 h^4 / 384 * 12 gamma^2 = 2.3e-6 per unit coefficient; outside the grid the
// intercept.
static void test_svc_grid_one_gaussian() {
  RowMatrixXd sv(2, 3);
  sv << 0.1, -0.2, 0.3, 0.1, -0.2, 0.3;  // the same point twice (one per class), coefficients 1.5 + -0.5
  Eigen::RowVectorXd coef(2);
  coef << 1.5, -0.5;
  const SvcClassifier svc(two_class_svc(sv, coef, 2.0));
  const SvcGrid grid(svc, 0.05);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const double x[3] = {u(rng), u(rng), u(rng)};
    const double d2 = (x[0] - 0.1) * (x[0] - 0.1) + (x[1] + 0.2) * (x[1] + 0.2) + (x[2] - 0.3) * (x[2] - 0.3);
    worst = std::max(worst, std::abs(grid.decision_value(x) - (1.0 * std::exp(-2.0 * d2) + 0.3)));
  }
  CHECK(worst < 3e-6);
  CHECK(worst > 0);  // interpolated, not the exact sum
  const double far[3] = {40.0, 0.0, 0.0};
  CHECK(grid.decision_value(far) == 0.3);
  double p_grid[2], p_exact[2];
  const double x[3] = {0.2, -0.1, 0.25};
  grid.predict_proba(x, p_grid);
  svc.predict_proba(x, p_exact);
  CHECK_NEAR(p_grid[0], p_exact[0], 2e-6);
  CHECK_NEAR(p_grid[0] + p_grid[1], 1.0, 1e-12);
  CHECK(grid.nodes_computed() > 0 && grid.nodes_computed() < grid.nodes_total());
  CHECK(throws([&] { SvcGrid(svc, 0.0); }));
  CHECK(throws([&] { SvcGrid(svc, 1e-4); }));  // too many nodes
}

// Many support vectors of both signs: the table against the exact kernel sum (the vector kernels where the
// CPU has them), at random points and next to the support vectors.
static void test_svc_grid_against_the_exact_sum() {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 0.4);
  std::uniform_real_distribution<double> c(-0.1, 0.1);
  RowMatrixXd sv(300, 3);
  Eigen::RowVectorXd coef(300);
  for (int i = 0; i < 300; ++i) {
    for (int k = 0; k < 3; ++k) sv(i, k) = n(rng);
    coef[i] = c(rng);
  }
  const SvcClassifier svc(two_class_svc(sv, coef, 10.0));
  const SvcGrid grid(svc, 0.05);
  // the nodes computed by the portable loop (no vector kernels) give the same table
  const SvcGrid portable(SvcClassifier(two_class_svc(sv, coef, 10.0), VectorIsa::Portable), 0.05);
  double worst = 0, apart = 0;
  for (int i = 0; i < 3000; ++i) {
    double x[3];
    for (int k = 0; k < 3; ++k) x[k] = i % 2 ? sv(i % 300, k) + 0.05 * n(rng) : 2.5 * n(rng);
    double exact;
    svc.decision_values(x, &exact);
    worst = std::max(worst, std::abs(grid.decision_value(x) - exact));
    apart = std::max(apart, std::abs(grid.decision_value(x) - portable.decision_value(x)));
  }
  CHECK(worst < 2e-4);
  CHECK(apart < 1e-6);
}

int main() {
  test_svc_grid_one_gaussian();
  test_svc_grid_against_the_exact_sum();
  test_knn_worked_example();
  test_ovr_decision_values_worked_example();
  return hri_intent::test::finish("test_classifiers");
}
