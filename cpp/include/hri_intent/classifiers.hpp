// Inference for classifiers trained in Python (scikit-learn) and loaded into
// the core: KNN with uniform votes (knn.hpp) and RBF SVC with Platt
// probabilities (svc.hpp), both reproducing scikit-learn's outputs; here the
// variant that holds either and the 1-D Bayes threshold.
#pragma once

#include <variant>
#include <vector>

#include "hri_intent/knn.hpp"
#include "hri_intent/svc.hpp"

namespace hri_intent {

/// Any classifier of the thesis's model selection.
using Classifier = std::variant<KnnClassifier, SvcClassifier>;

int classifier_n_features(const Classifier& c);
int classifier_n_classes(const Classifier& c);
const std::vector<int>& classifier_classes(const Classifier& c);
void classifier_predict_proba(const Classifier& c, const double* x, double* probs);
int classifier_predict(const Classifier& c, const double* x);
/// Probability of the label `positive_label` (the modality score in [0, 1]).
/// NaN if x is not finite. @throws InvalidArgument if the label is not a class.
double classifier_positive_score(const Classifier& c, const double* x, int positive_label = 1);

/// 1-D Bayes-risk threshold (thesis Sec. 3.3.2): `positive_below` says the
/// positive class lies at values <= threshold (gaze distance) or >= (fused score).
struct BayesThreshold {
  double threshold;
  bool positive_below;
  bool classify(double v) const { return positive_below ? v <= threshold : v >= threshold; }
};

}  // namespace hri_intent
