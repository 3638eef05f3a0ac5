// Score-level fusion of the three modalities.
#include <cmath>
#include <limits>

#include "harness.hpp"
#include "hri_intent/gaze.hpp"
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

constexpr double kDeg = 3.14159265358979323846 / 180;

// The eyes' veto: read eyes looking more than eye_aside_rad off the camera cap the fused score
// below the threshold whatever the head and the posture; unread eyes (NaN angle) leave it.
static void test_eyes_veto() {
  RowMatrixXd H(2, 3);
  H << 0, 0, 0, 1, 1, 1;
  RowMatrixXd P(2, 1);
  P << 0, 1;
  IntentModel im{KnnClassifier(H, {1, 0}, 1), HeadRepresentation::FaceDirection, Alignment::LookAt,
                 KnnClassifier(P, {0, 1}, 1)};
  im.use_eye_gaze = true;
  im.eye_aside_rad = 15.4 * kDeg;
  im.eye_contact_width_rad = 3.4 * kDeg;
  im.fusion.missing = MissingPolicy::FaceRequired;
  im.validate();
  PersonFeatures f{{0, 0, 0}, 0.0, 1.0};  // frontal head, gaze on the camera, square shoulders
  CHECK(score_features(im, f).potential_intent);  // eyes not read
  f.eye_off_camera_rad = 5 * kDeg;
  CHECK(score_features(im, f).potential_intent);
  f.eye_off_camera_rad = 20 * kDeg;
  const IntentScores aside = score_features(im, f);
  CHECK(!aside.potential_intent && aside.fused < im.fusion.threshold);
  // the features from an observation: the mean eye vector's angle from the line to the camera
  const Vec3 p(0, 0, 1.5), to_camera(0, 0, -1);
  const Vec3 turned(std::sin(0.3), 0, -std::cos(0.3));
  CHECK_NEAR(eye_off_camera_rad(p, turned, turned), 0.3, 1e-12);
  CHECK_NEAR(eye_off_camera_rad(p, to_camera, to_camera), 0.0, 1e-12);
  const FaceObservation fo{p, Mat3::Identity(), turned, turned, true};
  double joints[75] = {};
  CHECK(std::isnan(extract_features(im, &fo, joints).eye_off_camera_rad));  // beyond eye_gaze_max_distance_m
  im.eye_gaze_max_distance_m = std::numeric_limits<double>::infinity();   // the camera front end's eyes
  CHECK_NEAR(extract_features(im, &fo, joints).eye_off_camera_rad, 0.3, 1e-12);
  im.use_eye_gaze = false;  // thesis mode: the eyes are never read, never veto
  CHECK(std::isnan(extract_features(im, &fo, joints).eye_off_camera_rad));
}

int main() {
  test_fusion();
  test_face_required();
  test_eyes_veto();
  return hri_intent::test::finish("test_intent");
}
