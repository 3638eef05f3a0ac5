#include "hri_intent/classifiers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace hri_intent {

int classifier_n_features(const Classifier& c) {
  return std::visit([](const auto& m) { return m.n_features(); }, c);
}
int classifier_n_classes(const Classifier& c) {
  return std::visit([](const auto& m) { return m.n_classes(); }, c);
}
const std::vector<int>& classifier_classes(const Classifier& c) {
  return std::visit([](const auto& m) -> const std::vector<int>& { return m.classes(); }, c);
}
void classifier_predict_proba(const Classifier& c, const double* x, double* probs) {
  std::visit([&](const auto& m) { m.predict_proba(x, probs); }, c);
}
int classifier_predict(const Classifier& c, const double* x) {
  return std::visit([&](const auto& m) { return m.predict(x); }, c);
}

double classifier_positive_score(const Classifier& c, const double* x, int positive_label) {
  const auto& cls = classifier_classes(c);
  const auto it = std::find(cls.begin(), cls.end(), positive_label);
  if (it == cls.end()) throw InvalidArgument("classifier has no class " + std::to_string(positive_label));
  const int nf = classifier_n_features(c);
  for (int i = 0; i < nf; ++i)
    if (!std::isfinite(x[i])) return std::numeric_limits<double>::quiet_NaN();
  std::array<double, 64> probs;
  if (cls.size() > probs.size()) throw InvalidArgument("classifier has too many classes for a score");
  classifier_predict_proba(c, x, probs.data());
  return probs[it - cls.begin()];
}

}  // namespace hri_intent
