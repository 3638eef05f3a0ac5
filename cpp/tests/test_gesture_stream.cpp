// C++ tests of the streaming gesture detector's rules on synthetic bodies
// (default mode): landmark filtering, the motion gate, gaps, the trunk
// without the hips, two-arm segments, early and single reports.
#include <cmath>
#include <random>
#include <vector>

#include "gesture_fixtures.hpp"
#include "harness.hpp"
#include "hri_intent/gesture_stream.hpp"

using namespace hri_intent;
using namespace hri_intent::test;

namespace {
struct Run {
  std::vector<GestureResult> found;
  std::vector<double> at;  // time of each report
  bool ever_recording = false;
};

template <class Pose>
Run run(const GestureClassifier& clf, double fps, double seconds, double jitter_px, Pose pose, unsigned seed = 1) {
  GestureStream s(&clf);
  std::mt19937 rng(seed);
  Run r;
  std::vector<GestureResult> out;
  for (int i = 0; i < static_cast<int>(seconds * fps); ++i) {
    const double t = i / fps;
    Body b;
    pose(b, t);
    BodyFrame f = frame(t, b, rng, jitter_px);
    if (s.feed(f, out))
      for (auto& g : out) r.found.push_back(g), r.at.push_back(t);
    r.ever_recording = r.ever_recording || s.recording();
  }
  if (s.flush(out))
    for (auto& g : out) r.found.push_back(g), r.at.push_back(seconds);
  return r;
}
}  // namespace

static void test_jittered_still_person_never_opens_a_movement() {
  const GestureClassifier clf = classifier();
  for (double fps : {10.0, 30.0}) {
    const Run r = run(clf, fps, 60, 5.0, [](Body&, double) {});
    CHECK(!r.ever_recording);
    CHECK(r.found.empty());
  }
}

static void test_a_one_frame_jump_opens_nothing() {
  // A MediaPipe-like glitch: the wrist jumps 216 px for one frame, every 2 s.
  const GestureClassifier clf = classifier();
  const Run r = run(clf, 30, 20, 2.0, [](Body& b, double t) {
    if (t > 0.5 && std::fmod(t, 2.0) < 0.5 / 30)
      b.set(body25::kRWrist, b.j[3 * body25::kRWrist] + 216, b.j[3 * body25::kRWrist + 1]);
  });
  CHECK(!r.ever_recording);
  // ... or for two frames (30 FPS): a jump is followed only once confirmed for 0.1 s
  const Run r2 = run(clf, 30, 20, 2.0, [](Body& b, double t) {
    if (t > 0.5 && std::fmod(t, 2.0) < 1.5 / 30)
      b.set(body25::kRWrist, b.j[3 * body25::kRWrist] + 216, b.j[3 * body25::kRWrist + 1]);
  });
  CHECK(!r2.ever_recording);
  // a real fast move at 10 FPS (0.8 shoulder widths in one frame, then held) is followed on the next frame
  GestureStream s(&clf);
  std::mt19937 rng(2);
  std::vector<GestureResult> out;
  double followed = -1;
  for (int i = 0; i < 30; ++i) {
    const double t = i / 10.0;
    Body b;
    if (t > 1.0 + 1e-9) b.set(body25::kRWrist, 320 - kW / 2 - 8, 200 + 0.55 * kW);
    s.feed(frame(t, b, rng, 0.0), out);
    if (followed < 0 && std::abs(s.last_filtered().joints[3 * body25::kRWrist + 1] - (200 + 0.55 * kW)) < 0.1 * kW)
      followed = t;
  }
  CHECK(followed > 1.15 && followed < 1.25);
}

static void test_a_raised_arm_held_still_ends_the_movement() {
  GestureConfig c = config();
  c.still_end_raised_s = 2.0;
  const GestureClassifier clf = classifier(c);
  GestureStream s(&clf);
  std::mt19937 rng(3);
  std::vector<GestureResult> out;
  double opened = -1, closed = -1;
  for (int i = 0; i < 30 * 10; ++i) {  // raise the hand in 0.6 s from t = 1 s, then hold it (3 px jitter)
    const double t = i / 30.0;
    Body b;
    const double up = (t - 1.0) / 0.6;
    b.set(body25::kRWrist, 320 - kW / 2 - 8 - 0.3 * kW * std::min(1.0, std::max(0.0, up)),
          lerp(200 + 1.35 * kW, 200 - 0.1 * kW, up));
    s.feed(frame(t, b, rng, 3.0), out);
    if (s.recording() && opened < 0) opened = t;
    if (!s.recording() && opened >= 0 && closed < 0) closed = t;
  }
  CHECK(opened >= 0.9 && opened < 1.4);
  CHECK(closed > 1.6 + 1.9 && closed < 1.6 + 2.6);  // still_end_raised_s after the hand stopped
}

static void test_short_gaps_are_bridged() {
  // The wrist moves at constant speed, missing for 0.2 s: the kept frames of
  // the movement hold it on the line between; a 0.6 s gap is held at the last
  // filtered position for max_gap_s (0.3 s), then stays missing.
  const GestureClassifier clf = classifier();
  for (double gap : {0.2, 0.6}) {
    GestureStream s(&clf);
    std::mt19937 rng(1);
    std::vector<GestureResult> out;
    auto y_at = [](double t) { return 430 - 200 * std::max(0.0, t - 0.5); };  // rising 200 px/s from t = 0.5 s
    for (int i = 0; i < 72; ++i) {
      const double t = i / 30.0;
      Body b;
      b.set(body25::kRWrist, 240, y_at(t));
      if (t > 1.0 + 1e-9 && t < 1.0 + gap + 1e-9) b.set(body25::kRWrist, 0, 0), b.j[3 * body25::kRWrist + 2] = 0;
      s.feed(frame(t, b, rng, 0.0), out);
    }
    CHECK(s.recording());
    const std::vector<BodyFrame>& m = s.movement();
    int inside = 0, bridged = 0, held = 0, missing = 0;
    double last_seen_y = 0;
    for (const BodyFrame& f : m) {
      const double y = f.joints[3 * body25::kRWrist + 1];
      if (f.t <= 1.0 + 1e-9) last_seen_y = y;
      if (!(f.t > 1.0 + 1e-9 && f.t < 1.0 + gap + 1e-9)) continue;
      ++inside;
      const bool within = f.t - 1.0 < 0.3 - 1e-6, beyond = f.t - 1.0 > 0.3 + 1e-6;  // max_gap_s after the last sighting
      if (y == 0) missing += !within;
      else if (y == last_seen_y) held += !beyond;
      else bridged += std::abs(y - y_at(f.t)) < 25.0;  // the filter lags a little
    }
    CHECK(inside > 0);
    if (gap < 0.3) {
      CHECK(bridged == inside);
    } else {
      CHECK(held >= 8 && held + missing == inside);  // ~0.3 s at 30 FPS held, the rest missing
    }
  }
}

int main() {
  test_jittered_still_person_never_opens_a_movement();
  test_a_one_frame_jump_opens_nothing();
  test_a_raised_arm_held_still_ends_the_movement();
  test_short_gaps_are_bridged();
  return finish("test_gesture_stream");
}
