// Score-level fusion of the three modalities.
#include <cmath>

#include "hri_intent/intent.hpp"
#include "harness.hpp"

using namespace hri_intent;

static void test_fusion() {
  FusionConfig cfg;
  const IntentScores s = fuse_scores(cfg, 1.0, 1.0, 0.0);
  CHECK_NEAR(s.fused, 0.62, 1e-15);
  CHECK(s.potential_intent);
  const IntentScores m = fuse_scores(cfg, std::nan(""), std::nan(""), 0.5);
  CHECK(m.measured == kPosture);
  CHECK_NEAR(m.fused, 0.5, 1e-15);
  CHECK(!fuse_scores(cfg, std::nan(""), std::nan(""), std::nan("")).potential_intent);
}

int main() {
  test_fusion();
  return hri_intent::test::finish("test_intent");
}
