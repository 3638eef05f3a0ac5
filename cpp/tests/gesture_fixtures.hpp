// Synthetic bodies and a small gesture classifier shared by the gesture
// tests (test_gesture_classifier, test_gesture_stream).
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hri_intent/gesture.hpp"

namespace hri_intent::test {

constexpr double kW = 175.0;  // shoulder width (px), as in the thesis recordings

// An upright frontal body (px, image y down): shoulders at y = 200, arms hanging.
struct Body {
  double j[75] = {};
  void set(int k, double x, double y) { j[3 * k] = x, j[3 * k + 1] = y, j[3 * k + 2] = 0.8; }
  Body() {
    set(body25::kNose, 320, 200 - 0.62 * kW);
    set(body25::kNeck, 320, 200);
    set(body25::kRShoulder, 320 - kW / 2, 200);
    set(body25::kLShoulder, 320 + kW / 2, 200);
    set(body25::kRElbow, 320 - kW / 2 - 5, 200 + 0.7 * kW);
    set(body25::kLElbow, 320 + kW / 2 + 5, 200 + 0.7 * kW);
    set(body25::kRWrist, 320 - kW / 2 - 8, 200 + 1.35 * kW);
    set(body25::kLWrist, 320 + kW / 2 + 8, 200 + 1.35 * kW);
    set(body25::kMidHip, 320, 200 + 1.42 * kW);
    set(body25::kREye, 305, 200 - 0.7 * kW);
    set(body25::kLEye, 335, 200 - 0.7 * kW);
  }
};

inline BodyFrame frame(double t, const Body& b, std::mt19937& rng, double jitter_px) {
  BodyFrame f;
  f.t = t;
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 75; ++k) f.joints[k] = b.j[k];
  for (int k = 0; k < 25; ++k)
    if (f.joints[3 * k + 2] > 0 && jitter_px > 0)
      f.joints[3 * k] += jitter_px * n(rng), f.joints[3 * k + 1] += jitter_px * n(rng);
  return f;
}

inline double lerp(double a, double b, double w) { return a + (b - a) * std::min(1.0, std::max(0.0, w)); }

// Right arm of a wave at time s into it: raised in 0.8 s (hand above the
// shoulder), then the forearm swings sideways (1.25 Hz, +-0.35 widths).
inline void wave_right(Body& b, double s) {
  const double sx = 320 - kW / 2, sy = 200;
  const double up = std::min(1.0, s / 0.8);
  const double swing = s > 0.8 ? 0.35 * kW * std::sin(2 * kPi * 1.25 * (s - 0.8)) : 0.0;
  b.set(body25::kRElbow, lerp(sx - 5, sx - 0.6 * kW, up), lerp(sy + 0.7 * kW, sy + 0.1 * kW, up));
  b.set(body25::kRWrist, lerp(sx - 8, sx - 0.6 * kW, up) + swing, lerp(sy + 1.35 * kW, sy - 0.55 * kW, up));
}

// Segment labels by hand-picked angle rows (Table 5.1 meanings): KNN k=1.
inline Classifier segment_rules() {
  const double rows[][5] = {{0, 0, 0, 0, 0},    {-60, 0, 0, 0, 0}, {0, -60, 0, 0, 0},  {60, 0, 0, 0, 0},
                            {0, 60, 0, 0, 0},   {-5, 0, 40, 0, 0}, {-5, 0, -40, 0, 0}, {0, -5, 0, 40, 0},
                            {0, -5, 0, -40, 0}, {0, 0, 0, 0, 40},  {0, 0, 0, 0, -40}};
  const int labels[] = {0, 1, 2, 0, 0, 4, 5, 6, 7, 9, 10};
  RowMatrixXd X(11, 5);
  for (int i = 0; i < 11; ++i)
    for (int k = 0; k < 5; ++k) X(i, k) = rows[i][k];
  return KnnClassifier(X, std::vector<int>(labels, labels + 11), 1);
}

// One-state HMMs over the 11 labels + end symbol (11): each model emits its
// gesture's labels. Models: 0 handshake_right, 1 wave_right, 2 bow, 3 pray, 4 none.
inline std::vector<DiscreteHmm> bank() {
  const std::vector<std::vector<int>> emits = {{1, 0}, {1, 4, 5, 0}, {9, 10}, {8, 0}, {0}};
  std::vector<DiscreteHmm> out;
  for (const auto& e : emits) {
    RowMatrixXd E = RowMatrixXd::Constant(1, 12, 1e-4);
    for (int s : e) E(0, s) = 1.0;
    E(0, 11) = 0.5;  // the end symbol
    E /= E.sum();
    out.emplace_back(std::vector<double>{1.0}, RowMatrixXd::Ones(1, 1), E);
  }
  return out;
}

inline GestureConfig config() {
  GestureConfig c;
  c.angles = AngleConvention::Geometric;
  c.gate_bw_per_s = 1.0;
  c.trunk_gate_bw_per_s = 0.35;
  c.still_end_s = 1.0;
  c.ignore_lowering = true;
  c.wave_hand_above_shoulder_bw = 0.6;
  c.min_loglik_per_symbol = -20;
  return c;
}

inline GestureClassifier classifier(GestureConfig c = config()) {
  return GestureClassifier(segment_rules(), bank(), 4, 11, c, {{0, 1, 0}});
}

}  // namespace hri_intent::test
