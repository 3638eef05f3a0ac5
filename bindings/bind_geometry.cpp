// Rotations, head-pose, gaze and posture features.
#include "common.hpp"
#include "hri_intent/gaze.hpp"
#include "hri_intent/head_pose.hpp"
#include "hri_intent/posture.hpp"
#include "hri_intent/rotation.hpp"

namespace hri_intent::bind {

namespace {

// Apply f(row_in) -> Eigen vector of size out_d over (n, in_d) or (in_d,).
template <int OutD, typename F>
py::array_t<double> map_rows(const DArray& a, py::ssize_t in_d, const char* name, F f) {
  const py::ssize_t n = rows_of(a, in_d, name);
  py::array_t<double> out =
      a.ndim() == 1 ? py::array_t<double>({py::ssize_t(OutD)}) : py::array_t<double>({n, py::ssize_t(OutD)});
  const double* src = a.data();
  double* dst = out.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::Matrix<double, OutD, 1> v = f(src + i * in_d);
    for (int j = 0; j < OutD; ++j) dst[i * OutD + j] = v[j];
  }
  return out;
}

// Posture feature over (25, 3) or (n, 25, 3).
template <typename F>
py::object posture_rows(const DArray& joints, double min_conf, F f) {
  if (joints.ndim() == 2) {
    require(joints.shape(0) == body25::kNumJoints && joints.shape(1) == 3,
            "joints: expected shape (25, 3) or (n, 25, 3)");
    return py::float_(f(joints.data(), min_conf));
  }
  require(joints.ndim() == 3 && joints.shape(1) == body25::kNumJoints && joints.shape(2) == 3,
          "joints: expected shape (25, 3) or (n, 25, 3)");
  const py::ssize_t n = joints.shape(0);
  py::array_t<double> out(n);
  for (py::ssize_t i = 0; i < n; ++i) out.mutable_data()[i] = f(joints.data() + i * 75, min_conf);
  return out;
}

}  // namespace

void bind_geometry(py::module_& m) {
  m.def("rot_x", &rot_x, py::arg("angle_rad"), "Rotation about x (right-handed).");
  m.def("rot_y", &rot_y, py::arg("angle_rad"), "Rotation about y (right-handed).");
  m.def("rot_z", &rot_z, py::arg("angle_rad"), "Rotation about z (right-handed).");
  m.def(
      "axis_angle_to_matrix", [](const DArray& v) { return axis_angle_to_matrix(vec3(v, "rotvec")); },
      py::arg("rotvec"), "Rotation vector (axis * angle, rad) -> 3x3 matrix.");
  m.def(
      "matrix_to_axis_angle", [](const DArray& R) { return Vec3(matrix_to_axis_angle(mat3(R, "R"))); }, py::arg("R"),
      "3x3 rotation -> rotation vector with angle in [0, pi].");
  m.def(
      "quaternion_to_matrix",
      [](const DArray& q) {
        require(q.ndim() == 1 && q.shape(0) == 4, "quaternion: expected (x, y, z, w)");
        return quaternion_to_matrix(q.data()[0], q.data()[1], q.data()[2], q.data()[3]);
      },
      py::arg("xyzw"), "Quaternion (x, y, z, w) -> 3x3 matrix (normalised first).");
  m.def(
      "euler_from_matrix_thesis", [](const DArray& R) { return Vec3(euler_from_matrix_thesis(mat3(R, "R"))); },
      py::arg("R"), "Thesis Euler extraction: (x, y, z) with R = Rz(z) Ry(y) Rx(x).");
  m.def(
      "thesis_alignment",
      [](const DArray& p) {
        const ThesisAlignment a = thesis_alignment(vec3(p, "head_position_m"));
        return py::make_tuple(a.pan_rad, a.tilt_rad, a.Rp, a.Rt);
      },
      py::arg("head_position_m"), "Published camera-to-head alignment: (pan, tilt, Rp, Rt).");
  m.def(
      "look_at_alignment", [](const DArray& p) { return look_at_alignment(vec3(p, "head_position_m")); },
      py::arg("head_position_m"), "Ra with Ra e_z = p / |p| and no roll.");
  m.def("openface_rotation", &openface_rotation, py::arg("rx_rad"), py::arg("ry_rad"), py::arg("rz_rad"),
        "OpenFace head rotation R = Rx Ry Rz.");
  m.def(
      "openface_angles_from_rotation",
      [](const DArray& R) { return Vec3(openface_angles_from_rotation(mat3(R, "R"))); }, py::arg("R"));
  m.def("openface_to_thesis_orientation", &openface_to_thesis_orientation, py::arg("rx_rad"), py::arg("ry_rad"),
        py::arg("rz_rad"), "openface2_ros orientation Ry(pi) Rz(-Rz) Ry(Ry) Rx(-Rx).");
  m.def("face_forward", [](const DArray& R) { return Vec3(face_forward(mat3(R, "R"))); }, py::arg("head_rotation"));

  m.def(
      "thesis_head_angles",
      [](const DArray& p, const DArray& R, Alignment al) {
        return Vec3(thesis_head_angles(vec3(p, "head_position_m"), mat3(R, "head_rotation"), al));
      },
      py::arg("head_position_m"), py::arg("head_rotation"), py::arg("alignment") = Alignment::Published);
  m.def(
      "thesis_head_angles_openface",
      [](const DArray& T_mm, const DArray& R_rad, Alignment a) {
        const py::ssize_t n = rows_of(T_mm, 3, "pose_T_mm");
        require(rows_of(R_rad, 3, "pose_R_rad") == n && R_rad.ndim() == T_mm.ndim(),
                "pose_T_mm and pose_R_rad must have the same shape");
        const double* r = R_rad.data();
        py::ssize_t i = 0;
        return map_rows<3>(T_mm, 3, "pose_T_mm", [&](const double* t) {
          const double* rr = r + 3 * (i++);
          return thesis_head_angles_openface(Vec3(t[0], t[1], t[2]), Vec3(rr[0], rr[1], rr[2]), a);
        });
      },
      py::arg("pose_T_mm"), py::arg("pose_R_rad"), py::arg("alignment") = Alignment::Published,
      "Thesis head features from OpenFace pose_T (mm) and pose_R (rad); (3,) or (n, 3).");
  m.def(
      "face_direction_angles",
      [](const DArray& p, const DArray& R) {
        return Vec3(face_direction_angles(vec3(p, "head_position_m"), mat3(R, "head_rotation")));
      },
      py::arg("head_position_m"), py::arg("head_rotation"), "Wrap-safe (yaw, pitch, roll) in rad, 0 = frontal.");
  m.def(
      "face_direction_angles_from_thesis",
      [](const DArray& a) {
        return map_rows<3>(a, 3, "thesis_angles",
                           [](const double* v) { return face_direction_angles_from_thesis(Vec3(v[0], v[1], v[2])); });
      },
      py::arg("thesis_angles"), "Wrap-safe (yaw, pitch, roll) from thesis features; (3,) or (n, 3).");

  m.def(
      "gaze_point",
      [](const DArray& p, const DArray& g) {
        const GazePoint q = gaze_point(vec3(p, "head_position_m"), vec3(g, "gaze_dir"));
        return py::make_tuple(q.x_m, q.y_m, q.distance_m, q.hits_plane);
      },
      py::arg("head_position_m"), py::arg("gaze_dir"), "(x_m, y_m, distance_m, hits_plane).");
  m.def(
      "gaze_score",
      [](const DArray& d, double t) {
        py::array_t<double> out(std::vector<py::ssize_t>(d.shape(), d.shape() + d.ndim()));
        for (py::ssize_t i = 0; i < d.size(); ++i) out.mutable_data()[i] = gaze_score(d.data()[i], t);
        return out;
      },
      py::arg("distance_m"), py::arg("threshold_m"), "Thesis score mapping around the gaze threshold.");
  m.def(
      "eye_off_camera_rad",
      [](const DArray& p, const DArray& l, const DArray& r) {
        return eye_off_camera_rad(vec3(p, "head_position_m"), vec3(l, "gaze_left"), vec3(r, "gaze_right"));
      },
      py::arg("head_position_m"), py::arg("gaze_left"), py::arg("gaze_right"),
      "Angle (rad) between the mean eye vector and the line to the camera; NaN if undefined.");
  m.def("eye_contact_score", &eye_contact_score, py::arg("angle_rad"), py::arg("aside_rad"), py::arg("width_rad"),
        "1 / (1 + exp((angle - aside) / width)): 0.5 at aside_rad, 1 for an infinite aside_rad.");
  m.def(
      "shoulder_width_px", [](const DArray& j, double c) { return posture_rows(j, c, shoulder_width_px); },
      py::arg("joints"), py::arg("min_confidence") = 0.0,
      "|x_RShoulder - x_LShoulder| (px), NaN if missing; (25,3) or (n,25,3).");
  m.def(
      "shoulder_width_ratio", [](const DArray& j, double c) { return posture_rows(j, c, shoulder_width_ratio); },
      py::arg("joints"), py::arg("min_confidence") = 0.0,
      "Shoulder width / torso length (negative seen from the back), NaN if undefined.");
  m.def(
      "seen_from_back",
      [](const DArray& j, double c) {
        return posture_rows(j, c, [](const double* p, double mc) { return seen_from_back(p, mc) ? 1.0 : 0.0; });
      },
      py::arg("joints"), py::arg("min_confidence") = 0.0,
      "1.0 for a body seen from the back (right shoulder image-right of the left, or ears without nose and eyes), else "
      "0.0.");
}

}  // namespace hri_intent::bind
