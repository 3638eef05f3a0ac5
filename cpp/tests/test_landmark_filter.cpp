// The landmark filter alone: the One Euro update against the filter written
// out step by step, a one-frame glitch dropped, a confirmed jump followed, a
// short gap bridged linearly and a long one started afresh, the hanging
// wrist imputed below its elbow.
#include <cmath>
#include <vector>

#include "harness.hpp"
#include "hri_intent/landmark_filter.hpp"

using namespace hri_intent;

namespace {
constexpr double kScale = 175.0;  // shoulder width (px) given to the filter
constexpr int kJ = body25::kNose;

BodyFrame empty_frame(double t) {
  BodyFrame f{};
  f.t = t;
  f.measured = 0;
  return f;
}

BodyFrame one_joint(double t, int joint, double x, double y, double c = 0.9) {
  BodyFrame f = empty_frame(t);
  f.joints[3 * joint] = x, f.joints[3 * joint + 1] = y, f.joints[3 * joint + 2] = c;
  return f;
}

bool measured(const BodyFrame& f, int joint) { return (f.measured >> joint) & 1u; }
double x_of(const BodyFrame& f, int joint) { return f.joints[3 * joint]; }
double y_of(const BodyFrame& f, int joint) { return f.joints[3 * joint + 1]; }
}  // namespace

// Casiez et al.'s One Euro filter on (x, y), written out: the speed estimate
// is low-passed at d_cutoff, the position at min_cutoff + beta * speed (the
// speed in shoulder widths / s), the smoothing factor of a cutoff fc over a
// step Te being 1 / (1 + 1 / (2 pi fc Te)); the confidence c scales it by
// min(1, c / full_confidence).
static void test_one_euro_against_the_filter_written_out() {
  GestureConfig cfg;
  cfg.filter_min_cutoff_hz = 1.5;
  cfg.filter_beta = 0.8;
  cfg.filter_d_cutoff_hz = 2.0;
  cfg.filter_full_confidence = 0.3;
  LandmarkFilter filter(cfg);
  const double t[] = {0.0, 0.04, 0.07, 0.12, 0.15, 0.2, 0.24};  // uneven steps
  const double zx[] = {300, 306, 311, 322, 325, 340, 338};
  const double zy[] = {200, 198, 190, 185, 187, 170, 172};
  const double zc[] = {0.9, 0.9, 0.15, 0.9, 0.6, 0.9, 0.3};  // 0.15: half weight
  double x = zx[0], y = zy[0], dx = 0, dy = 0;
  BodyFrame out{};
  for (int i = 0; i < 7; ++i) {
    filter.filter(one_joint(t[i], kJ, zx[i], zy[i], zc[i]), kScale, out);
    if (i > 0) {
      const double te = t[i] - t[i - 1];
      const double ad = 1.0 / (1.0 + 1.0 / (2 * kPi * cfg.filter_d_cutoff_hz * te));
      dx = dx + ad * ((zx[i] - x) / te - dx);
      dy = dy + ad * ((zy[i] - y) / te - dy);
      const double fc = cfg.filter_min_cutoff_hz + cfg.filter_beta * std::sqrt(dx * dx + dy * dy) / kScale;
      const double a = std::min(1.0, zc[i] / cfg.filter_full_confidence) / (1.0 + 1.0 / (2 * kPi * fc * te));
      x = x + a * (zx[i] - x);
      y = y + a * (zy[i] - y);
    }
    CHECK_NEAR(x_of(out, kJ), x, 1e-9);
    CHECK_NEAR(y_of(out, kJ), y, 1e-9);
    CHECK(out.joints[3 * kJ + 2] == zc[i]);
    CHECK(measured(out, kJ) && out.t == t[i]);
    CHECK(filter.n_bridges() == 0);
  }
  // it did smooth: the last output is not the last measurement
  CHECK(std::abs(x_of(out, kJ) - zx[6]) > 1.0);
  // joints never seen are missing (0, 0, 0), not measured
  CHECK(out.joints[3 * body25::kNeck] == 0 && out.joints[3 * body25::kNeck + 2] == 0 && !measured(out, body25::kNeck));
  // without a body scale no joint is accepted
  LandmarkFilter unscaled(cfg);
  unscaled.filter(one_joint(0, kJ, 300, 200), 0.0, out);
  CHECK(x_of(out, kJ) == 0 && !measured(out, kJ));
}

// A joint at rest jumps 200 px for one frame (beyond jump_bw + jump_bw_per_s
// * dt): that frame holds the filtered position, the jump is never followed,
// and the held frame is bridged once the joint is back.
static void test_a_one_frame_glitch_is_dropped() {
  GestureConfig cfg;
  LandmarkFilter filter(cfg);
  BodyFrame out{};
  const double dt = 1.0 / 30;
  for (int i = 0; i < 10; ++i) {
    const bool glitch = i == 5;
    filter.filter(one_joint(i * dt, kJ, glitch ? 500 : 300, 200), kScale, out);
    CHECK(x_of(out, kJ) == 300 && y_of(out, kJ) == 200);  // at rest the filter holds 300 exactly
    CHECK(measured(out, kJ) == !glitch);
    if (i == 6) {  // back: the glitch frame is bridged between frames 4 and 6
      CHECK(filter.n_bridges() == 1);
      const LandmarkFilter::Bridge& b = filter.bridge(0);
      CHECK(b.joint == kJ && b.t0 == 4 * dt && b.t1 == 6 * dt);
      CHECK(b.from[0] == 300 && b.to[0] == 300);
    } else {
      CHECK(filter.n_bridges() == 0);
    }
  }
  // a jump within the limit is filtered, not held
  filter.filter(one_joint(10 * dt, kJ, 330, 200), kScale, out);
  CHECK(measured(out, kJ) && x_of(out, kJ) > 300 && x_of(out, kJ) < 330);
}

// A jump that the measurements stay with is followed once confirmed for
// 0.1 s: at 30 FPS the third frame after it, at once (the new position, no
// lag); at 10 FPS the next frame.
static void test_a_confirmed_jump_is_followed() {
  GestureConfig cfg;
  for (double fps : {30.0, 10.0}) {
    LandmarkFilter filter(cfg);
    BodyFrame out{};
    int followed = -1;
    for (int i = 0; i < 12; ++i) {
      const double x = i >= 4 ? 600 : 300;
      filter.filter(one_joint(i / fps, kJ, x, 200), kScale, out);
      if (followed < 0 && x_of(out, kJ) == 600) followed = i;
      if (followed < 0) CHECK(x_of(out, kJ) == 300);  // held at the old position meanwhile
    }
    CHECK(followed == (fps == 30.0 ? 7 : 5));
    CHECK(measured(out, kJ) && x_of(out, kJ) == 600);
  }
}

// The joint moves at 120 px/s and is missing for 0.1 s (< max_gap_s): those
// frames hold its filtered position, unmeasured; when it is back the bridge
// puts them on the line from the position held to the new one. A gap longer
// than max_gap_s leaves the joint missing after max_gap_s, and the joint
// starts afresh (the measurement itself, no bridge).
static void test_gaps_bridged_or_started_afresh() {
  GestureConfig cfg;
  const double dt = 1.0 / 30;
  LandmarkFilter filter(cfg);
  BodyFrame out{};
  std::vector<BodyFrame> kept;
  for (int i = 0; i <= 12; ++i) {
    const double t = i * dt;
    const bool missing = i >= 8 && i <= 10;
    filter.filter(missing ? empty_frame(t) : one_joint(t, kJ, 300 + 120 * t, 200), kScale, out);
    if (missing) {
      CHECK(!measured(out, kJ) && x_of(out, kJ) == x_of(kept.back(), kJ));
      CHECK(out.joints[3 * kJ + 2] == 0.9);  // held: present with its last confidence
    }
    if (i == 11) {
      CHECK(filter.n_bridges() == 1);
      const LandmarkFilter::Bridge& b = filter.bridge(0);
      CHECK(b.joint == kJ && b.t0 == 7 * dt && b.t1 == 11 * dt);
      CHECK(b.from[0] == x_of(kept[7], kJ) && b.to[0] == x_of(out, kJ) && b.to[0] > b.from[0]);
      for (BodyFrame& f : kept) b.apply(f);
      for (int k = 8; k <= 10; ++k) {
        const double w = (k - 7) / 4.0;
        CHECK_NEAR(x_of(kept[k], kJ), b.from[0] + w * (b.to[0] - b.from[0]), 1e-9);
        CHECK_NEAR(y_of(kept[k], kJ), 200, 1e-9);
      }
      CHECK(x_of(kept[7], kJ) == b.from[0]);  // the frames at the ends are not touched
    } else {
      CHECK(filter.n_bridges() == 0);
    }
    kept.push_back(out);
  }
  // a 0.5 s gap with max_gap_s 0.25: held 0.25 s, then missing; afterwards the raw measurement
  GestureConfig short_gaps = cfg;
  short_gaps.max_gap_s = 0.25;
  LandmarkFilter long_gap(short_gaps);
  int held = 0, lost = 0;
  for (int i = 0; i <= 30; ++i) {
    const double t = i * dt;
    const bool missing = i >= 6 && i < 21;
    long_gap.filter(missing ? empty_frame(t) : one_joint(t, kJ, 300 + 120 * t, 200), kScale, out);
    if (missing) {
      held += x_of(out, kJ) != 0;
      lost += x_of(out, kJ) == 0 && out.joints[3 * kJ + 2] == 0;
    }
    if (i == 21) {
      CHECK(long_gap.n_bridges() == 0);
      CHECK(x_of(out, kJ) == 300 + 120 * t && measured(out, kJ));
    }
  }
  CHECK(held == 7 && lost == 8);  // held while t - 5/30 <= 0.25 (7 frames at 30 FPS)
  // reset forgets the tracks: the next measurement is taken as it is
  long_gap.reset();
  long_gap.filter(one_joint(5.0, kJ, 100, 100), kScale, out);
  CHECK(x_of(out, kJ) == 100 && y_of(out, kJ) == 100 && long_gap.n_bridges() == 0);
}

// A close person: the elbow below the shoulder, the wrist never seen and
// nothing seen lower than the elbow: the wrist is put a forearm below the
// elbow, weakly confident and not measured. A hip seen below the elbow (the
// lower body in view) or an upper arm not pointing down: no imputation.
static void test_a_hanging_wrist_out_of_view_is_imputed() {
  GestureConfig cfg;
  BodyFrame raw = empty_frame(0);
  auto set = [&raw](int j, double x, double y) {
    raw.joints[3 * j] = x, raw.joints[3 * j + 1] = y, raw.joints[3 * j + 2] = 0.9;
  };
  set(body25::kRShoulder, 232, 400);
  set(body25::kLShoulder, 408, 400);
  set(body25::kRElbow, 228, 400 + 0.7 * kScale);
  set(body25::kLElbow, 412, 400 + 0.7 * kScale);
  BodyFrame out{};
  LandmarkFilter filter(cfg);
  filter.filter(raw, kScale, out);
  const double upper = std::hypot(228.0 - 232.0, 0.7 * kScale);
  CHECK_NEAR(x_of(out, body25::kRWrist), 228, 1e-12);
  CHECK_NEAR(y_of(out, body25::kRWrist), 400 + 0.7 * kScale + 0.96 * upper, 1e-9);
  CHECK(out.joints[3 * body25::kRWrist + 2] == 0.05 && !measured(out, body25::kRWrist));
  CHECK_NEAR(x_of(out, body25::kLWrist), 412, 1e-12);
  // the lower body in view: the hip below the elbows
  BodyFrame with_hip = raw;
  with_hip.joints[3 * body25::kMidHip] = 320, with_hip.joints[3 * body25::kMidHip + 1] = 400 + 1.4 * kScale;
  with_hip.joints[3 * body25::kMidHip + 2] = 0.9;
  LandmarkFilter seen_lower(cfg);
  seen_lower.filter(with_hip, kScale, out);
  CHECK(x_of(out, body25::kRWrist) == 0 && out.joints[3 * body25::kRWrist + 2] == 0);
  // the right upper arm held out sideways: only the left wrist is imputed
  BodyFrame arm_out = raw;
  arm_out.joints[3 * body25::kRElbow] = 232 - 0.7 * kScale, arm_out.joints[3 * body25::kRElbow + 1] = 400;
  LandmarkFilter sideways(cfg);
  sideways.filter(arm_out, kScale, out);
  CHECK(x_of(out, body25::kRWrist) == 0 && x_of(out, body25::kLWrist) == 412);
}

int main() {
  test_one_euro_against_the_filter_written_out();
  test_a_one_frame_glitch_is_dropped();
  test_a_confirmed_jump_is_followed();
  test_gaps_bridged_or_started_afresh();
  test_a_hanging_wrist_out_of_view_is_imputed();
  return hri_intent::test::finish("test_landmark_filter");
}
