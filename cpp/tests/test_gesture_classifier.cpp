// The gesture classifier alone (no stream): the HMM bank's decision on
// hand-made label sequences against the models' log-likelihoods worked out,
// a wave's frames segmented and classified, the hand-height rules and the
// structure checks.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gesture_fixtures.hpp"
#include "harness.hpp"
#include "hri_intent/gesture_classifier.hpp"

using namespace hri_intent;
using namespace hri_intent::test;

namespace {
const std::vector<std::string> kNames = {"handshake_right", "wave_right", "bow", "pray", "none"};

// The fixture's bank in closed form: one state each, so a sequence's
// log-likelihood is the sum of its symbols' log emission probabilities.
double expected_loglik(int model, const std::vector<int>& obs) {
  const std::vector<std::vector<int>> emits = {{1, 0}, {1, 4, 5, 0}, {9, 10}, {8, 0}, {0}};
  const double total = emits[model].size() + 0.5 + (12 - 1 - emits[model].size()) * 1e-4;
  double ll = 0;
  for (int s : obs) {
    double e = 1e-4;
    for (int k : emits[model]) e = k == s ? 1.0 : e;
    if (s == 11) e = 0.5;
    ll += std::log(e / total);
  }
  return ll;
}

std::vector<BodyFrame> frames_of(double fps, double seconds, void (*pose)(Body&, double)) {
  std::vector<BodyFrame> f;
  std::mt19937 rng(1);
  for (int i = 0; i < static_cast<int>(seconds * fps); ++i) {
    Body b;
    pose(b, i / fps);
    f.push_back(frame(i / fps, b, rng, 0.0));
  }
  return f;
}

// The right hand raised to `top_bw` above its shoulder in 0.8 s, then its
// forearm swung sideways (1.25 Hz, +-0.35 widths) until `lower_s`, then lowered in 0.6 s.
void wave_to(Body& b, double s, double top_bw, double lower_s) {
  const double sx = 320 - kW / 2, sy = 200;
  const double up = std::min(1.0, s / 0.8) - std::min(1.0, std::max(0.0, (s - lower_s) / 0.6));
  const double swing = s > 0.8 && s < lower_s ? 0.35 * kW * std::sin(2 * kPi * 1.25 * (s - 0.8)) : 0.0;
  b.set(body25::kRElbow, lerp(sx - 5, sx - 0.6 * kW, up), lerp(sy + 0.7 * kW, sy + 0.1 * kW, up));
  b.set(body25::kRWrist, lerp(sx - 8, sx - 0.6 * kW, up) + swing, lerp(sy + 1.35 * kW, sy - top_bw * kW, up));
}
void high_wave(Body& b, double s) { wave_to(b, s, 0.9, 3.2); }
void low_wave(Body& b, double s) { wave_to(b, s, 0.1, 3.2); }
void swinging_low(Body& b, double s) { wave_to(b, s, -0.8, 3.2); }

// The right arm stretched out sideways to the shoulder's height in 0.8 s
// (1.4 widths from the shoulder), held 1 s, lowered in 0.8 s: pointing.
void pointing_sideways(Body& b, double s) {
  const double sx = 320 - kW / 2, sy = 200;
  const double up = std::min(1.0, s / 0.8) - std::min(1.0, std::max(0.0, (s - 1.8) / 0.8));
  b.set(body25::kRElbow, lerp(sx - 5, sx - 0.7 * kW, up), lerp(sy + 0.7 * kW, sy + 0.1 * kW, up));
  b.set(body25::kRWrist, lerp(sx - 8, sx - 1.4 * kW, up), lerp(sy + 1.35 * kW, sy + 0.1 * kW, up));
}

bool has_label(const GestureResult& r, int label) {
  for (const auto& s : r.segments)
    if (s.label == label) return true;
  return false;
}
}  // namespace

static void test_label_sequences_by_hand() {
  const GestureClassifier clf = classifier();
  // a wave: raise, two swings, lower (+ the end symbol 11)
  const std::vector<int> wave = {1, 4, 5, 4, 5, 0};
  GestureResult r = clf.classify_labels(wave);
  CHECK(r.log_likelihoods.size() == 5);
  std::vector<int> obs = wave;
  obs.push_back(11);
  for (int m = 0; m < 5; ++m) CHECK_NEAR(r.log_likelihoods[m], expected_loglik(m, obs), 1e-9);
  CHECK(r.model == 1);
  CHECK_NEAR(r.margin, expected_loglik(1, obs) - expected_loglik(0, obs), 1e-9);  // handshake second
  // immediate repeats are one symbol; unknown segments are skipped
  const GestureResult once = clf.classify_labels({1, 0});
  CHECK(once.model == 0);
  CHECK_NEAR(once.log_likelihoods[0], expected_loglik(0, {1, 0, 11}), 1e-9);
  for (const std::vector<int>& same : {std::vector<int>{1, 1, 0}, std::vector<int>{1, kUnknownSegment, 0, 0}}) {
    const GestureResult s = clf.classify_labels(same);
    CHECK(s.model == 0);
    for (int m = 0; m < 5; ++m) CHECK(s.log_likelihoods[m] == once.log_likelihoods[m]);
  }
  // ... unless the models were trained without collapsing
  const GestureClassifier raw(segment_rules(), bank(), 4, 11, config(), {{0, 1, 0}}, {}, false);
  CHECK_NEAR(raw.classify_labels({1, 1, 0}).log_likelihoods[0], expected_loglik(0, {1, 1, 0, 11}), 1e-9);
  // the no-gesture model's win, nothing to score, a sequence too unlikely per symbol
  CHECK(clf.classify_labels({0}).model == -1);
  const GestureResult none = clf.classify_labels({});
  CHECK(none.model == -1 && none.log_likelihoods.empty());
  CHECK(clf.classify_labels({kUnknownSegment}).log_likelihoods.empty());
  GestureConfig strict = config();
  strict.min_loglik_per_symbol = -5.0;
  const GestureClassifier picky(segment_rules(), bank(), 4, 11, strict, {{0, 1, 0}});
  CHECK(clf.classify_labels({9, 3, 6}).model == 2);  // a bow with two unlikely symbols
  CHECK(picky.classify_labels({9, 3, 6}).model == -1);  // about -22.8 over 4 symbols < -5
  CHECK(picky.classify_labels({9, 10}).model == 2);
  // a margin required between the best two
  strict = config();
  strict.reject_margin = 1e6;
  CHECK(GestureClassifier(segment_rules(), bank(), 4, 11, strict, {{0, 1, 0}}).classify_labels(wave).model == -1);
}

// Frames -> segments -> labels -> decision: a wave's raise (1), forearm
// swings (4 / 5) and lowering (0), the bank's wave kept by the hand-height
// rule (its hand rose above wave_hand_above_shoulder_bw); the same wave done
// low is that arm's handshake.
static void test_a_wave_from_its_frames() {
  const GestureClassifier clf = classifier();
  const std::vector<BodyFrame> f = frames_of(30, 4.4, high_wave);
  const std::vector<GestureSegment> segs = clf.segment(f);
  CHECK(segs.size() >= 4);
  for (size_t i = 0; i < segs.size(); ++i) {
    CHECK(segs[i].parts == kRightArm);  // the left arm and the trunk never moved
    CHECK(segs[i].begin < segs[i].end && segs[i].end < static_cast<int>(f.size()));
    if (i > 0) CHECK(segs[i].begin >= segs[i - 1].begin);
  }
  const GestureResult r = clf.classify(f);
  CHECK(r.model == 1 && r.hmm_model == 1);
  CHECK(has_label(r, 1) && has_label(r, 4) && has_label(r, 5) && has_label(r, 0));
  CHECK(r.start_s == f.front().t && r.end_s == f.back().t);
  CHECK(r.segments.size() == segs.size());
  // so far (2.5 s, swinging): the segments the smoothing window (0.5 s, 15
  // frames) has passed, those ending by frame 74 - 7
  const std::vector<BodyFrame> first(f.begin(), f.begin() + 75);
  const GestureResult early = clf.classify_so_far(first);
  size_t complete = 0;
  for (const auto& s : clf.segment(first)) complete += s.end <= 67;
  CHECK(complete < clf.segment(first).size() && early.segments.size() == complete);
  for (const auto& s : early.segments) CHECK(s.end <= 67);
  CHECK(early.model == 1 && has_label(early, 4));
  // the hand only 0.1 widths above the shoulder: the bank's wave is the handshake
  const GestureResult low = clf.classify(frames_of(30, 4.4, low_wave));
  CHECK(low.hmm_model == 1 && low.model == 0);
  // without the rules the bank's word stands
  const GestureClassifier no_rules(segment_rules(), bank(), 4, 11, config());
  CHECK(no_rules.classify(frames_of(30, 4.4, low_wave)).model == 1);
  // the hand never came up to half a width below its shoulder (an arm swinging): no greeting
  const GestureResult swinging = clf.classify(frames_of(30, 4.4, swinging_low));
  CHECK(swinging.hmm_model >= 0 && swinging.hmm_model <= 1 && swinging.model == -1);
  CHECK(no_rules.classify(frames_of(30, 4.4, swinging_low)).model == swinging.hmm_model);
}

// With model names the default mode checks each decision against its
// gesture's structure: a handshake's hand is held forward (foreshortened,
// near its shoulder in the image), not stretched out sideways (pointing).
static void test_structure_checks() {
  CHECK(gesture_kind("handshake_right") == GestureKind::HandshakeRight);
  CHECK(gesture_kind("wave_left") == GestureKind::WaveLeft);
  CHECK(gesture_kind("pray") == GestureKind::Pray && gesture_kind("bow") == GestureKind::Bow);
  CHECK(gesture_kind("none") == GestureKind::Other && gesture_kind("Bow") == GestureKind::Other);
  const GestureClassifier unnamed = classifier();
  const GestureClassifier named(segment_rules(), bank(), 4, 11, config(), {{0, 1, 0}}, kNames);
  // the low wave's handshake (its hand within a width of the shoulder) passes
  const std::vector<BodyFrame> low = frames_of(30, 4.4, low_wave);
  CHECK(unnamed.classify(low).model == 0 && named.classify(low).model == 0);
  // the arm stretched out sideways: the rules' handshake, rejected by its structure
  const std::vector<BodyFrame> sideways = frames_of(30, 3.6, pointing_sideways);
  CHECK(unnamed.classify(sideways).model == 0);
  const GestureResult pointing = named.classify(sideways);
  CHECK(pointing.hmm_model == 1 && pointing.model == -1);
  // one name per model; rules within range
  CHECK(throws([] { GestureClassifier(segment_rules(), bank(), 4, 11, config(), {}, {"bow"}); }));
  CHECK(throws([] { GestureClassifier(segment_rules(), bank(), 4, 11, config(), {{0, 1, 2}}); }));
  CHECK(throws([] { GestureClassifier(segment_rules(), bank(), 5, 11, config()); }));
}

int main() {
  test_label_sequences_by_hand();
  test_a_wave_from_its_frames();
  test_structure_checks();
  return finish("test_gesture_classifier");
}
