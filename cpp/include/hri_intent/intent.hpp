// Potential-intent detector (thesis Sec. 3.3.4): three modality scores in
// [0, 1] fused as p = w_gaze * gaze + w_posture * posture + w_head * head.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "hri_intent/classifiers.hpp"
#include "hri_intent/head_pose.hpp"
#include "hri_intent/svc_grid.hpp"

namespace hri_intent {

/// Both head representations give three angles (the head-pose classifier's features).
constexpr int kHeadFeatures = 3;
enum class HeadRepresentation {
  ThesisEuler,    ///< thesis_head_angles (radians, near the +-pi wrap when frontal)
  FaceDirection,  ///< face_direction_angles (yaw, pitch, roll; radians, 0 = frontal)
};
enum class PostureFeature {
  ShoulderWidthPx,     ///< thesis: |x_RShoulder - x_LShoulder| in pixels (valid at about 1 m)
  ShoulderWidthRatio,  ///< shoulder width / torso length (any distance and image size)
};
/// What a modality that could not be measured contributes to the fusion.
enum class MissingPolicy {
  Renormalize,  ///< drop it: p = sum(w_i s_i) / sum(w_i) over the measured modalities
  CountAsZero,  ///< score 0 (e.g. no face found although the source sees faces = not looking)
  /// The source sees faces (camera, video, OpenFace): gaze and head that could
  /// not be measured score 0 (no face found = not turned to the camera), a
  /// missing posture is dropped; and potential intent also needs the face's
  /// own evidence, (w_gaze gaze + w_head head) / (w_gaze + w_head), to reach
  /// the threshold, so that posture alone never gives it.
  FaceRequired,
};

struct FusionConfig {
  double w_gaze = 0.47;     ///< survey weights of the thesis (32 people)
  double w_posture = 0.38;
  double w_head = 0.15;
  double threshold = 0.45;  ///< potential intent when p >= threshold (Bayes risk, 20 bins)
  MissingPolicy missing = MissingPolicy::Renormalize;

  /// @throws InvalidArgument unless the weights are finite, >= 0 and not all 0 and the threshold is in [0, 1].
  void validate() const;
};

/// Bit flags of the modalities that were measured.
enum Modality : std::uint8_t { kGaze = 1, kHead = 2, kPosture = 4 };

struct IntentScores {
  double gaze = 0, head = 0, posture = 0;  ///< NaN where not measured
  double fused = 0;                        ///< NaN when no modality was measured
  bool potential_intent = false;
  std::uint8_t measured = 0;               ///< Modality bits
};

/// Fuse three scores (NaN = not measured). `cfg` must have passed validate() (IntentModel::validate
/// checks it once when the model is built, not per person and frame).
IntentScores fuse_scores(const FusionConfig& cfg, double gaze, double head, double posture);

/// The eye-contact score's logistic scale when none is given (rad; the calibrated value is the configuration's).
constexpr double kEyeContactWidthRad = 0.05;

/// Everything inference needs; built from a model bundle.
struct IntentModel {
  Classifier head;
  HeadRepresentation head_representation = HeadRepresentation::ThesisEuler;
  Alignment alignment = Alignment::Published;
  Classifier posture;
  PostureFeature posture_feature = PostureFeature::ShoulderWidthPx;
  double gaze_threshold_m = 0.37;
  bool use_eye_gaze = false;          ///< published code: face direction only
  double eye_gaze_max_distance_m = 1.0;
  double min_joint_confidence = 0.0;
  FusionConfig fusion;
  int positive_label = 1;
  /// The eyes' veto: when the eye vectors are read (line_of_sight's rule) and look more than
  /// eye_aside_rad off the camera (eye_off_camera_rad), i.e. s = eye_contact_score(angle, eye_aside_rad,
  /// eye_contact_width_rad) is below 0.5, the fused score is capped at threshold * s / 0.5 and there is
  /// no potential intent, whatever the head and the posture say. +inf: no veto (the published computation).
  double eye_aside_rad = std::numeric_limits<double>::infinity();
  double eye_contact_width_rad = kEyeContactWidthRad;  ///< the eye-contact score's logistic scale (rad)
  /// The head classifier read from a table (tabulate_head_model); null: the exact kernel sum.
  std::shared_ptr<const SvcGrid> head_grid;
  /// The gaze point is found on the camera plane for a head at most this far (m): a farther head is moved
  /// along its line to the camera to this distance, its direction kept. The direction's error is an angle,
  /// so a tolerance in metres on the plane (gaze_threshold_m) tightens with distance until no far looker
  /// passes it; beyond this distance it stays an angle. +inf: the plane at any distance (the thesis).
  double gaze_plane_max_distance_m = std::numeric_limits<double>::infinity();

  /// @throws InvalidArgument if the classifiers do not fit the representations.
  void validate() const;
};

/// Score the head with the head classifier's table of node spacing `step_rad` (SvcGrid) when the
/// classifier is a two-class RBF SVC with probabilities; step_rad = 0, or another classifier: exact.
/// The interpolated score is within kHeadGridMaxError of the exact one at the default step (tested).
void tabulate_head_model(IntentModel& model, double step_rad);
constexpr double kHeadGridStepRad = 0.05;
constexpr double kHeadGridMaxError = 1e-4;

/// One person's face as a front end sees it (camera frame, metres).
struct FaceObservation {
  Vec3 head_position_m;
  Mat3 head_rotation;   ///< OpenFace convention (rotation.hpp)
  Vec3 gaze_left;       ///< eye vectors, camera frame ((0, 0, -1) looks at the camera)
  Vec3 gaze_right;
  bool eyes_valid = false;
};

/// The per-person features the classifiers read; NaN where not measurable.
struct PersonFeatures {
  double head[kHeadFeatures];  ///< rad, in the model's head representation
  double gaze_distance_m;
  double posture;
  /// rad, eye_off_camera_rad when the eye vectors are read, else NaN (the eyes' veto does not apply)
  double eye_off_camera_rad = std::numeric_limits<double>::quiet_NaN();
};

/// Features from raw observations. `face` may be null (not seen); `joints`
/// (25 x 3, row-major) may be null. Invalid geometry (z <= 0, non-rotation,
/// non-finite) makes that modality NaN instead of throwing.
PersonFeatures extract_features(const IntentModel& model, const FaceObservation* face, const double* joints);

/// Scores from features.
IntentScores score_features(const IntentModel& model, const PersonFeatures& f);

}  // namespace hri_intent
