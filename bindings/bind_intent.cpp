// The potential-intent model: feature extraction, scoring and fusion in batch.
#include "common.hpp"
#include "hri_intent/intent.hpp"
#include "people_arrays.hpp"

namespace hri_intent::bind {

namespace {

py::ssize_t check_len(const DArray& a, py::ssize_t n, const char* name) {
  require(a.ndim() == 1 && a.shape(0) == n, std::string(name) + ": expected shape (" + std::to_string(n) + ",)");
  return n;
}

}  // namespace

void bind_intent(py::module_& m) {
#ifdef HRI_INTENT_BENCH_HOOKS
  m.def(
      "_bench_intent_person",
      [](const IntentModel& im, const DArray& head_position_m, const DArray& head_rotation, const DArray& joints,
         int number, int repeat) {
        FaceObservation fo;
        fo.head_position_m = vec3(head_position_m, "head_position_m");
        fo.head_rotation = mat3(head_rotation, "head_rotation");
        fo.eyes_valid = false;
        require(joints.ndim() == 2 && joints.shape(0) == 25 && joints.shape(1) == 3, "joints: expected shape (25, 3)");
        const double* jp = joints.data();
        py::gil_scoped_release release;
        volatile double sink = 0;
        return bench_median_us([&] { sink = sink + score_features(im, extract_features(im, &fo, jp)).fused; }, number,
                               repeat);
      },
      py::arg("model"), py::arg("head_position_m"), py::arg("head_rotation"), py::arg("joints"),
      py::arg("number") = 10000, py::arg("repeat") = 7,
      "Benchmark: median microseconds of one person's potential intent (features + scores) timed in C++.");
#endif
  m.attr("HEAD_GRID_STEP_RAD") = kHeadGridStepRad;
  m.attr("HEAD_GRID_MAX_ERROR") = kHeadGridMaxError;
  m.attr("MEASURED_GAZE") = int(kGaze);
  m.attr("MEASURED_HEAD") = int(kHead);
  m.attr("MEASURED_POSTURE") = int(kPosture);

  m.def(
      "fuse_scores",
      [](const DArray& gaze, const DArray& head, const DArray& posture, const FusionConfig& cfg) {
        cfg.validate();
        const py::ssize_t n = check_len(gaze, gaze.ndim() == 1 ? gaze.shape(0) : -1, "gaze");
        check_len(head, n, "head");
        check_len(posture, n, "posture");
        ScoreArrays out(n);
        for (py::ssize_t i = 0; i < n; ++i)
          out.set(i, fuse_scores(cfg, gaze.data()[i], head.data()[i], posture.data()[i]));
        return out.to_dict();
      },
      py::arg("gaze"), py::arg("head"), py::arg("posture"), py::arg("fusion") = FusionConfig{},
      "Score-level fusion of (n,) arrays; NaN = modality not measured.");

  py::class_<PeopleBatch>(m, "PeopleBatch",
                          "n people of one frame as arrays, checked once (absent values are "
                          "placeholders with their flag cleared)")
      .def(py::init<BArray, DArray, DArray, DArray, DArray, BArray, DArray, BArray>(), py::kw_only(),
           py::arg("face_present"), py::arg("head_position_m"), py::arg("head_rotation"), py::arg("gaze_left"),
           py::arg("gaze_right"), py::arg("eyes_valid"), py::arg("joints"), py::arg("body_present"))
      .def_property_readonly(
          "n", [](const PeopleBatch& b) { return b.n; }, "number of people")
      .def("__len__", [](const PeopleBatch& b) { return b.n; });

  py::class_<IntentModel>(m, "IntentModel", "Everything the potential-intent detector needs at inference")
      .def(py::init([](const py::object& head, HeadRepresentation head_rep, Alignment alignment,
                       const py::object& posture, PostureFeature posture_feature, double gaze_threshold_m,
                       bool use_eye_gaze, double eye_max_m, double min_conf, const FusionConfig& fusion,
                       double eye_aside_rad, double eye_contact_width_rad, double head_grid_step_rad,
                       double gaze_plane_max_distance_m) {
             IntentModel im{to_classifier(head, "head_classifier"),
                            head_rep,
                            alignment,
                            to_classifier(posture, "posture_classifier"),
                            posture_feature,
                            gaze_threshold_m,
                            use_eye_gaze,
                            eye_max_m,
                            min_conf,
                            fusion,
                            1,
                            eye_aside_rad,
                            eye_contact_width_rad};
             im.gaze_plane_max_distance_m = gaze_plane_max_distance_m;
             im.validate();  // the one check of the configuration: not per person and frame
             tabulate_head_model(im, head_grid_step_rad);
             return im;
           }),
           py::kw_only(), py::arg("head_classifier"), py::arg("head_representation"), py::arg("alignment"),
           py::arg("posture_classifier"), py::arg("posture_feature"), py::arg("gaze_threshold_m"),
           py::arg("use_eye_gaze"), py::arg("eye_gaze_max_distance_m"), py::arg("min_joint_confidence"),
           py::arg("fusion") = FusionConfig{}, py::arg("eye_aside_rad") = std::numeric_limits<double>::infinity(),
           py::arg("eye_contact_width_rad") = kEyeContactWidthRad, py::arg("head_grid_step_rad") = 0.0,
           py::arg("gaze_plane_max_distance_m") = std::numeric_limits<double>::infinity())
      .def_readonly("head_representation", &IntentModel::head_representation)
      .def_readonly("alignment", &IntentModel::alignment)
      .def_readonly("posture_feature", &IntentModel::posture_feature)
      .def_readonly("gaze_threshold_m", &IntentModel::gaze_threshold_m)
      .def_readonly("use_eye_gaze", &IntentModel::use_eye_gaze)
      .def_readonly("eye_gaze_max_distance_m", &IntentModel::eye_gaze_max_distance_m)
      .def_readonly("gaze_plane_max_distance_m", &IntentModel::gaze_plane_max_distance_m)
      .def_readonly("min_joint_confidence", &IntentModel::min_joint_confidence)
      .def_readonly("eye_aside_rad", &IntentModel::eye_aside_rad)
      .def_readonly("eye_contact_width_rad", &IntentModel::eye_contact_width_rad)
      .def_readonly("fusion", &IntentModel::fusion)
      .def_property_readonly(
          "head_grid_step_rad", [](const IntentModel& im) { return im.head_grid ? im.head_grid->step() : 0.0; },
          "the head classifier's table spacing (rad; 0: the exact kernel sum)")
      .def_property_readonly(
          "head_grid_nodes",
          [](const IntentModel& im) {
            return im.head_grid ? py::make_tuple(im.head_grid->nodes_computed(), im.head_grid->nodes_total())
                                : py::make_tuple(0L, 0L);
          },
          "(nodes computed so far, nodes of the whole table) of the head classifier's table")
      .def(
          "score_features",
          [](const IntentModel& im, const DArray& head, const DArray& gaze_d, const DArray& posture) {
            constexpr int hf = kHeadFeatures;
            const py::ssize_t n = rows_of(head, hf, "head_features");
            require(head.ndim() == 2, "head_features: expected shape (n, 3)");
            check_len(gaze_d, n, "gaze_distance_m");
            check_len(posture, n, "posture_feature");
            ScoreArrays out(n);
            {
              py::gil_scoped_release release;
              for (py::ssize_t i = 0; i < n; ++i) {
                PersonFeatures f{{0, 0, 0}, gaze_d.data()[i], posture.data()[i]};
                for (int j = 0; j < hf; ++j) f.head[j] = head.data()[i * hf + j];
                out.set(i, score_features(im, f));
              }
            }
            return out.to_dict();
          },
          py::arg("head_features"), py::arg("gaze_distance_m"), py::arg("posture_feature"),
          "Scores from features (n people); NaN rows/values = modality not measured.")
      .def(
          "score_people",
          [](const IntentModel& im, const PeopleBatch& people) {
            const py::ssize_t n = people.n;
            ScoreArrays out(n);
            py::array_t<double> head_feat({n, py::ssize_t(kHeadFeatures)}), gaze_d(n), posture(n);
            {
              py::gil_scoped_release release;
              for (py::ssize_t i = 0; i < n; ++i) {
                const FaceObservation fo = people.face(i);
                const PersonFeatures f = extract_features(im, people.has_face(i) ? &fo : nullptr,
                                                          people.has_body(i) ? people.joints_of(i) : nullptr);
                for (int j = 0; j < kHeadFeatures; ++j) head_feat.mutable_data()[kHeadFeatures * i + j] = f.head[j];
                gaze_d.mutable_data()[i] = f.gaze_distance_m;
                posture.mutable_data()[i] = f.posture;
                out.set(i, score_features(im, f));
              }
            }
            py::dict d = out.to_dict();
            d["head_features"] = head_feat;
            d["gaze_distance_m"] = gaze_d;
            d["posture_feature"] = posture;
            return d;
          },
          py::arg("people"), "One frame, n people: features, three scores, fused score and decision per person.");
}

}  // namespace hri_intent::bind
