// One frame's people as the numpy arrays the batch entry points take
// (IntentModel.score_people, Pipeline.step): a PeopleBatch, bound as a class
// and checked once when it is built; and the score arrays they return.
#pragma once

#include <cstdint>

#include "common.hpp"
#include "hri_intent/intent.hpp"

namespace hri_intent::bind {

using BArray = py::array_t<bool, py::array::c_style | py::array::forcecast>;

/// n people of one frame (absent values are placeholders with their flag cleared).
struct PeopleBatch {
  BArray face_present;      ///< (n,)
  DArray head_position_m;   ///< (n, 3) camera frame, metres
  DArray head_rotation;     ///< (n, 3, 3) OpenFace convention
  DArray gaze_left;         ///< (n, 3) unit eye vectors, camera frame
  DArray gaze_right;        ///< (n, 3)
  BArray eyes_valid;        ///< (n,)
  DArray joints;            ///< (n, 25, 3) BODY_25 x_px, y_px, confidence
  BArray body_present;      ///< (n,)
  py::ssize_t n = 0;

  /// Throws InvalidArgument unless every array describes the same n people.
  PeopleBatch(BArray face_present_, DArray head_position_m_, DArray head_rotation_, DArray gaze_left_,
              DArray gaze_right_, BArray eyes_valid_, DArray joints_, BArray body_present_)
      : face_present(std::move(face_present_)), head_position_m(std::move(head_position_m_)),
        head_rotation(std::move(head_rotation_)), gaze_left(std::move(gaze_left_)), gaze_right(std::move(gaze_right_)),
        eyes_valid(std::move(eyes_valid_)), joints(std::move(joints_)), body_present(std::move(body_present_)) {
    require(face_present.ndim() == 1, "face_present: expected shape (n,)");
    n = face_present.shape(0);
    require(head_position_m.ndim() == 2 && head_position_m.shape(0) == n && head_position_m.shape(1) == 3,
            "head_position_m: expected shape (n, 3)");
    require(head_rotation.ndim() == 3 && head_rotation.shape(0) == n && head_rotation.shape(1) == 3 &&
                head_rotation.shape(2) == 3,
            "head_rotation: expected shape (n, 3, 3)");
    for (const DArray* g : {&gaze_left, &gaze_right})
      require(g->ndim() == 2 && g->shape(0) == n && g->shape(1) == 3, "gaze vectors: expected shape (n, 3)");
    require(eyes_valid.ndim() == 1 && eyes_valid.shape(0) == n, "eyes_valid: expected shape (n,)");
    require(joints.ndim() == 3 && joints.shape(0) == n && joints.shape(1) == 25 && joints.shape(2) == 3,
            "joints: expected shape (n, 25, 3)");
    require(body_present.ndim() == 1 && body_present.shape(0) == n, "body_present: expected shape (n,)");
  }

  FaceObservation face(py::ssize_t i) const {
    FaceObservation fo;
    const double* p = head_position_m.data() + 3 * i;
    fo.head_position_m = Vec3(p[0], p[1], p[2]);
    fo.head_rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(head_rotation.data() + 9 * i);
    const double* gl = gaze_left.data() + 3 * i;
    const double* gr = gaze_right.data() + 3 * i;
    fo.gaze_left = Vec3(gl[0], gl[1], gl[2]);
    fo.gaze_right = Vec3(gr[0], gr[1], gr[2]);
    fo.eyes_valid = eyes_valid.data()[i];
    return fo;
  }
  bool has_face(py::ssize_t i) const { return face_present.data()[i]; }
  bool has_body(py::ssize_t i) const { return body_present.data()[i]; }
  const double* joints_of(py::ssize_t i) const { return joints.data() + 75 * i; }
};

/// Per-person scores as numpy arrays (gaze, head, posture, fused, potential_intent, measured).
struct ScoreArrays {
  py::array_t<double> gaze, head, posture, fused;
  py::array_t<bool> intent;
  py::array_t<std::uint8_t> measured;
  explicit ScoreArrays(py::ssize_t n) : gaze(n), head(n), posture(n), fused(n), intent(n), measured(n) {}
  void set(py::ssize_t i, const IntentScores& s) {
    gaze.mutable_data()[i] = s.gaze;
    head.mutable_data()[i] = s.head;
    posture.mutable_data()[i] = s.posture;
    fused.mutable_data()[i] = s.fused;
    intent.mutable_data()[i] = s.potential_intent;
    measured.mutable_data()[i] = s.measured;
  }
  py::dict to_dict() const {
    py::dict d;
    d["gaze"] = gaze;
    d["head"] = head;
    d["posture"] = posture;
    d["fused"] = fused;
    d["potential_intent"] = intent;
    d["measured"] = measured;
    return d;
  }
};

}  // namespace hri_intent::bind
