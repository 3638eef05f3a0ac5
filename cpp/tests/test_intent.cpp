// Score-level fusion of the three modalities.
#include <cmath>

#include "harness.hpp"
#include "hri_intent/intent.hpp"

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

// A source that sees faces: no face = gaze and head 0, and the face's own
// score (0.47 g + 0.15 h) / 0.62 must reach the threshold too.
static void test_face_required() {
  FusionConfig cfg;
  cfg.missing = MissingPolicy::FaceRequired;
  const IntentScores body_only = fuse_scores(cfg, std::nan(""), std::nan(""), 1.0);
  CHECK_NEAR(body_only.fused, 0.38, 1e-15);  // 0.38 * 1 / (0.47 + 0.15 + 0.38)
  CHECK(!body_only.potential_intent);
  const IntentScores face_only = fuse_scores(cfg, 0.9, 0.9, std::nan(""));
  CHECK_NEAR(face_only.fused, 0.9, 1e-15);  // the missing posture is dropped
  CHECK(face_only.potential_intent);
  // fused 0.47 * 0.2 + 0.15 * 0.3 + 0.38 = 0.519 >= 0.45, but the face's score (0.094 + 0.045) / 0.62 = 0.224 is not
  const IntentScores aside = fuse_scores(cfg, 0.2, 0.3, 1.0);
  CHECK_NEAR(aside.fused, 0.519, 1e-12);
  CHECK(!aside.potential_intent);
  cfg.missing = MissingPolicy::Renormalize;
  CHECK(fuse_scores(cfg, 0.2, 0.3, 1.0).potential_intent);  // the body-only fallback would say yes
}

int main() {
  test_fusion();
  test_face_required();
  return hri_intent::test::finish("test_intent");
}
