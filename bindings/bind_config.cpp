// The typed seam: every mode as a Python enum (the names are the strings of
// the TOML configuration) and the configuration structs as classes with
// readable fields, checked once when they are used to build a model.
#include "common.hpp"
#include "hri_intent/pipeline.hpp"

namespace hri_intent::bind {

void bind_config(py::module_& m) {
  py::enum_<Alignment>(m, "Alignment", "How the camera is turned to the head before the head rotation is read")
      .value("published", Alignment::Published, "the published code: R = Rp Rt Rh")
      .value("look_at", Alignment::LookAt, "the rotation relative to the head-to-camera line");
  py::enum_<HeadRepresentation>(m, "HeadRepresentation", "The head-pose features the head classifier reads")
      .value("thesis_euler", HeadRepresentation::ThesisEuler, "the thesis's Euler angles (rad, frontal near +-pi)")
      .value("face_direction", HeadRepresentation::FaceDirection, "wrap-safe yaw, pitch, roll (rad, 0 = frontal)");
  py::enum_<PostureFeature>(m, "PostureFeature", "The posture feature the posture classifier reads")
      .value("shoulder_width_px", PostureFeature::ShoulderWidthPx, "thesis: shoulder width in pixels")
      .value("shoulder_width_ratio", PostureFeature::ShoulderWidthRatio, "shoulder width / torso length");
  py::enum_<MissingPolicy>(m, "MissingPolicy", "What an unmeasured modality contributes to the fusion")
      .value("renormalize", MissingPolicy::Renormalize, "the weighted mean of the measured modalities")
      .value("zero", MissingPolicy::CountAsZero, "score the missing modality 0")
      .value("face_required", MissingPolicy::FaceRequired,
             "no face = gaze and head 0, a missing posture dropped; the face's own score must reach the threshold too");
  py::enum_<Engagement::State>(m, "EngagementState", "A person's engagement state (ROS4HRI's names)")
      .value("unknown", Engagement::kUnknown)
      .value("disengaged", Engagement::kDisengaged)
      .value("engaging", Engagement::kEngaging)
      .value("engaged", Engagement::kEngaged)
      .value("disengaging", Engagement::kDisengaging);

  py::class_<FusionConfig>(m, "FusionConfig", "Score-level fusion p = w_gaze gaze + w_posture posture + w_head head")
      .def(py::init([](double w_gaze, double w_posture, double w_head, double threshold, MissingPolicy missing) {
             return FusionConfig{w_gaze, w_posture, w_head, threshold, missing};
           }),
           py::kw_only(), py::arg("w_gaze") = FusionConfig{}.w_gaze, py::arg("w_posture") = FusionConfig{}.w_posture,
           py::arg("w_head") = FusionConfig{}.w_head, py::arg("threshold") = FusionConfig{}.threshold,
           py::arg("missing") = FusionConfig{}.missing)
      .def_readwrite("w_gaze", &FusionConfig::w_gaze)
      .def_readwrite("w_posture", &FusionConfig::w_posture)
      .def_readwrite("w_head", &FusionConfig::w_head)
      .def_readwrite("threshold", &FusionConfig::threshold, "potential intent when the fused score >= this")
      .def_readwrite("missing", &FusionConfig::missing)
      .def("validate", &FusionConfig::validate, "Raises ValueError on bad weights or threshold.");

  py::class_<EngagementParams>(m, "EngagementParams", "Engagement hysteresis, in seconds")
      .def(py::init([](double engage_after_s, double disengage_after_s, double max_gap_s) {
             return EngagementParams{engage_after_s, disengage_after_s, max_gap_s};
           }),
           py::kw_only(), py::arg("engage_after_s") = EngagementParams{}.engage_after_s,
           py::arg("disengage_after_s") = EngagementParams{}.disengage_after_s,
           py::arg("max_gap_s") = EngagementParams{}.max_gap_s)
      .def_readwrite("engage_after_s", &EngagementParams::engage_after_s)
      .def_readwrite("disengage_after_s", &EngagementParams::disengage_after_s)
      .def_readwrite("max_gap_s", &EngagementParams::max_gap_s)
      .def("validate", &EngagementParams::validate);

  py::class_<PipelineConfig>(m, "PipelineConfig", "The per-person streaming pipeline's settings")
      .def(py::init([](const EngagementParams& engagement, bool gate_open, double person_unseen_s, int max_people,
                       bool restart_without_face) {
             PipelineConfig c;
             c.engagement = engagement;
             c.gate_open = gate_open;
             c.person_unseen_s = person_unseen_s;
             c.max_people = max_people;
             c.restart_without_face = restart_without_face;
             return c;
           }),
           py::kw_only(), py::arg("engagement") = EngagementParams{}, py::arg("gate_open") = PipelineConfig{}.gate_open,
           py::arg("person_unseen_s") = PipelineConfig{}.person_unseen_s,
           py::arg("max_people") = PipelineConfig{}.max_people,
           py::arg("restart_without_face") = PipelineConfig{}.restart_without_face)
      .def_readwrite("engagement", &PipelineConfig::engagement)
      .def_readwrite("gate_open", &PipelineConfig::gate_open, "analyse gestures whatever the intent")
      .def_readwrite("person_unseen_s", &PipelineConfig::person_unseen_s, "a person unseen this long has left (s)")
      .def_readwrite("max_people", &PipelineConfig::max_people, "skeletons per frame beyond this are ignored")
      .def_readwrite("restart_without_face", &PipelineConfig::restart_without_face,
                     "a frame without a face restarts the engagement of a person not yet engaged")
      .def("validate", &PipelineConfig::validate);
}

}  // namespace hri_intent::bind
