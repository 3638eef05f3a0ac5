// Rotations, head pose, gaze and posture features against hand-computed values.
#include <cmath>
#include <utility>

#include "harness.hpp"
#include "hri_intent/gaze.hpp"
#include "hri_intent/head_pose.hpp"
#include "hri_intent/posture.hpp"
#include "hri_intent/rotation.hpp"

using namespace hri_intent;
using hri_intent::test::throws;

static void test_rotations() {
  // rot_z(90 deg) maps x to y.
  const Vec3 y = rot_z(kPi / 2) * Vec3::UnitX();
  CHECK_NEAR(y.x(), 0.0, 1e-15);
  CHECK_NEAR(y.y(), 1.0, 1e-15);
  // Euler extraction inverts R = Rz Ry Rx.
  const Mat3 R = rot_z(0.3) * rot_y(-0.2) * rot_x(1.1);
  const Vec3 e = euler_from_matrix_thesis(R);
  CHECK_NEAR(e.x(), 1.1, 1e-12);
  CHECK_NEAR(e.y(), -0.2, 1e-12);
  CHECK_NEAR(e.z(), 0.3, 1e-12);
  // Axis-angle round trip at pi.
  const Vec3 v(0, kPi, 0);
  CHECK((axis_angle_to_matrix(matrix_to_axis_angle(axis_angle_to_matrix(v))) - rot_y(kPi)).norm() < 1e-12);
  CHECK(throws([] { look_at_alignment(Vec3(0, 0, -1)); }));
}

static void test_head_and_gaze() {
  const Vec3 p(0.4, -0.3, 1.2);
  const Mat3 facing = look_at_alignment(p);
  CHECK(face_direction_angles(p, facing).norm() < 1e-12);
  const Vec3 a = thesis_head_angles(Vec3(0, 0, 1), Mat3::Identity());
  CHECK_NEAR(std::abs(a.x()), kPi, 1e-12);
  CHECK_NEAR(std::abs(a.z()), kPi, 1e-12);
  // Hand-computed gaze point: 1 m away looking at (0.3, 0.4) on the camera plane.
  const GazePoint g = gaze_point(Vec3(0, 0, 1), Vec3(0.3, 0.4, -1));
  CHECK(g.hits_plane);
  CHECK_NEAR(g.distance_m, 0.5, 1e-12);
  CHECK_NEAR(gaze_score(0.0, 0.37), 1.0, 1e-15);
  CHECK_NEAR(gaze_score(0.37, 0.37), 0.5, 1e-15);
  CHECK_NEAR(gaze_score(2.0, 0.37), 0.0, 1e-15);
}

static void test_posture() {
  std::vector<double> j(75, 0.0);
  auto set = [&](int i, double x, double y) {
    j[3 * i] = x;
    j[3 * i + 1] = y;
    j[3 * i + 2] = 0.9;
  };
  set(body25::kNeck, 320, 200);
  set(body25::kRShoulder, 270, 200);
  set(body25::kLShoulder, 370, 200);
  set(body25::kMidHip, 320, 350);
  CHECK_NEAR(shoulder_width_px(j.data()), 100.0, 1e-12);
  CHECK_NEAR(shoulder_width_ratio(j.data()), 100.0 / 150.0, 1e-12);
  CHECK(!seen_from_back(j.data()));
  // from the back: the subject's right shoulder on the image's right
  std::swap(j[3 * body25::kRShoulder], j[3 * body25::kLShoulder]);
  CHECK(seen_from_back(j.data()));
  CHECK_NEAR(shoulder_width_ratio(j.data()), -100.0 / 150.0, 1e-12);
  CHECK_NEAR(shoulder_width_px(j.data()), 100.0, 1e-12);  // the thesis feature stays unsigned
  std::swap(j[3 * body25::kRShoulder], j[3 * body25::kLShoulder]);
  set(body25::kREar, 300, 150);  // an ear without nose or eyes: the back of a head
  CHECK(seen_from_back(j.data()));
  set(body25::kNose, 320, 160);
  CHECK(!seen_from_back(j.data()));
  j[3 * body25::kLShoulder] = j[3 * body25::kLShoulder + 1] = 0;
  CHECK(std::isnan(shoulder_width_px(j.data())));
}

int main() {
  test_rotations();
  test_head_and_gaze();
  test_posture();
  return hri_intent::test::finish("test_geometry");
}
