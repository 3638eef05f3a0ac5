#include "hri_intent/intent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hri_intent/gaze.hpp"
#include "hri_intent/posture.hpp"
#include "hri_intent/rotation.hpp"

namespace hri_intent {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

void FusionConfig::validate() const {
  for (double v : {w_gaze, w_head, w_posture})
    if (!(v >= 0) || !std::isfinite(v)) throw InvalidArgument("fusion weights must be finite and >= 0");
  if (!(w_gaze + w_head + w_posture > 0)) throw InvalidArgument("fusion weights must not all be 0");
  if (!(threshold >= 0 && threshold <= 1)) throw InvalidArgument("fusion threshold must be in [0, 1]");
}

IntentScores fuse_scores(const FusionConfig& cfg, double gaze, double head, double posture) {
  const double w[3] = {cfg.w_gaze, cfg.w_head, cfg.w_posture};
  IntentScores out;
  out.gaze = gaze;
  out.head = head;
  out.posture = posture;
  const double s[3] = {gaze, head, posture};
  const std::uint8_t bit[3] = {kGaze, kHead, kPosture};
  const bool face_required = cfg.missing == MissingPolicy::FaceRequired;
  double num = 0, den = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(s[i])) {
      out.measured |= bit[i];
      num += w[i] * s[i];
      den += w[i];
    } else if (cfg.missing == MissingPolicy::CountAsZero || (face_required && i < 2)) {
      den += w[i];  // gaze (0) and head (1) are the face's modalities
    }
  }
  if (out.measured == 0) {
    out.fused = kNaN;
    out.potential_intent = false;
    return out;
  }
  if (cfg.missing == MissingPolicy::CountAsZero) den = w[0] + w[1] + w[2];
  out.fused = den > 0 ? num / den : kNaN;
  out.potential_intent = std::isfinite(out.fused) && out.fused >= cfg.threshold;
  if (face_required && out.potential_intent) {
    const double face_w = w[0] + w[1];
    const double face_num = (std::isfinite(gaze) ? w[0] * gaze : 0.0) + (std::isfinite(head) ? w[1] * head : 0.0);
    out.potential_intent = face_w > 0 && face_num / face_w >= cfg.threshold;
  }
  return out;
}

void IntentModel::validate() const {
  if (classifier_n_features(head) != kHeadFeatures)
    throw InvalidArgument("head-pose classifier expects " + std::to_string(classifier_n_features(head)) +
                          " features but the head representation gives " + std::to_string(kHeadFeatures));
  if (classifier_n_features(posture) != 1) throw InvalidArgument("posture classifier must take exactly 1 feature");
  for (const Classifier* c : {&head, &posture}) {
    const auto& cls = classifier_classes(*c);
    if (std::find(cls.begin(), cls.end(), positive_label) == cls.end())
      throw InvalidArgument("classifier has no positive class " + std::to_string(positive_label));
    if (std::holds_alternative<SvcClassifier>(*c) && !std::get<SvcClassifier>(*c).has_probability())
      throw InvalidArgument("an SVC used for a modality score must carry Platt probabilities");
  }
  if (!(gaze_threshold_m > 0 && gaze_threshold_m < 1)) throw InvalidArgument("gaze threshold must be in (0, 1) m");
  if (!(eye_gaze_max_distance_m >= 0)) throw InvalidArgument("eye_gaze_max_distance_m must be >= 0");
  if (!(gaze_plane_max_distance_m > 0)) throw InvalidArgument("gaze_plane_max_distance_m must be > 0");
  if (!(eye_aside_rad > 0) || !(eye_contact_width_rad > 0) || !std::isfinite(eye_contact_width_rad))
    throw InvalidArgument("eye_aside_rad must be > 0 (inf: no veto) and eye_contact_width_rad finite and > 0");
  fusion.validate();
}

void tabulate_head_model(IntentModel& m, double step_rad) {
  if (!(step_rad >= 0) || !std::isfinite(step_rad)) throw InvalidArgument("head grid step must be finite and >= 0");
  m.head_grid.reset();
  const auto* svc = std::get_if<SvcClassifier>(&m.head);
  if (step_rad == 0 || svc == nullptr || svc->n_classes() != 2 || svc->n_features() != kHeadFeatures ||
      !svc->has_probability())
    return;
  m.head_grid = std::make_shared<const SvcGrid>(*svc, step_rad);
}

namespace {
double head_score(const IntentModel& m, const double* head) {
  if (!m.head_grid) return classifier_positive_score(m.head, head, m.positive_label);
  for (int i = 0; i < kHeadFeatures; ++i)
    if (!std::isfinite(head[i])) return kNaN;
  double probs[2];
  m.head_grid->predict_proba(head, probs);
  const auto& cls = classifier_classes(m.head);
  return probs[cls[0] == m.positive_label ? 0 : 1];
}
}  // namespace

PersonFeatures extract_features(const IntentModel& m, const FaceObservation* face, const double* joints) {
  PersonFeatures f{{kNaN, kNaN, kNaN}, kNaN, kNaN, kNaN};
  if (face != nullptr) {
    const Vec3& p = face->head_position_m;
    const bool geometry_ok = p.allFinite() && p.z() > 0 && is_rotation(face->head_rotation, 1e-5);
    if (geometry_ok) {
      const Vec3 forward = face_forward(face->head_rotation);
      if (m.head_representation == HeadRepresentation::ThesisEuler) {
        const Vec3 a = thesis_head_angles(p, face->head_rotation, m.alignment);
        f.head[0] = a.x();
        f.head[1] = a.y();
        f.head[2] = a.z();
      } else {
        const Vec3 a = face_direction_angles(p, face->head_rotation);
        f.head[0] = a.x();
        f.head[1] = a.y();
        f.head[2] = a.z();
      }
      const Vec3 sight = line_of_sight(p, forward, face->gaze_left, face->gaze_right, face->eyes_valid, m.use_eye_gaze,
                                       m.eye_gaze_max_distance_m);
      // a head farther than gaze_plane_max_distance_m is measured as if at that distance, its direction kept
      const double r = p.norm();
      const Vec3 p_plane = r > m.gaze_plane_max_distance_m ? Vec3(p * (m.gaze_plane_max_distance_m / r)) : p;
      f.gaze_distance_m = gaze_point(p_plane, sight).distance_m;
      if (eyes_read(p, face->gaze_left, face->gaze_right, face->eyes_valid, m.use_eye_gaze, m.eye_gaze_max_distance_m))
        f.eye_off_camera_rad = eye_off_camera_rad(p, face->gaze_left, face->gaze_right);
    }
  }
  if (joints != nullptr) {
    f.posture = m.posture_feature == PostureFeature::ShoulderWidthPx
                    ? shoulder_width_px(joints, m.min_joint_confidence)
                    : shoulder_width_ratio(joints, m.min_joint_confidence);
  }
  return f;
}

IntentScores score_features(const IntentModel& m, const PersonFeatures& f) {
  const double gaze = std::isnan(f.gaze_distance_m) ? kNaN : gaze_score(f.gaze_distance_m, m.gaze_threshold_m);
  const double head = head_score(m, f.head);
  // a negative shoulder-width ratio is a body seen from the back: not facing, whatever the classifier's tail says
  const double posture = f.posture < 0 ? 0.0 : classifier_positive_score(m.posture, &f.posture, m.positive_label);
  IntentScores out = fuse_scores(m.fusion, gaze, head, posture);
  // The eyes decide when they are read: eyes looking aside outweigh a frontal head and posture (a
  // person turned to the robot who looks past it is not asking for it); continuous in the angle.
  if (std::isfinite(f.eye_off_camera_rad) && std::isfinite(out.fused)) {
    const double eye = eye_contact_score(f.eye_off_camera_rad, m.eye_aside_rad, m.eye_contact_width_rad);
    if (eye < 0.5) {
      out.fused = std::min(out.fused, m.fusion.threshold * eye / 0.5);
      out.potential_intent = false;
    }
  }
  return out;
}

}  // namespace hri_intent
