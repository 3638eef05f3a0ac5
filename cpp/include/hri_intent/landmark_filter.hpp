// The gesture stream's landmark filter (default mode): one person's BODY_25
// joints smoothed frame by frame before the motion gate sees them.
#pragma once

#include "hri_intent/body_frame.hpp"
#include "hri_intent/gesture_config.hpp"

namespace hri_intent {

/// Per joint: a One Euro filter (GestureConfig::filter_*, confidence
/// weighted) on the frames' timestamps; a measurement further than jump_bw +
/// jump_bw_per_s * dt from the filtered position is held back until the
/// measurements have stayed with it for 0.1 s (a real fast move, then followed
/// at once) and dropped otherwise (a glitch); a joint not seen for at most
/// max_gap_s is held at its filtered position, and once it is seen again the
/// frames in between are to be bridged linearly (bridges()); a wrist hanging
/// below the image's bottom edge is imputed below its elbow.
class LandmarkFilter {
 public:
  /// A gap of one joint closed by the last frame: the frames kept since t0
  /// and before t1 get the joint on the line from `from` to `to` (apply).
  struct Bridge {
    int joint;
    double t0, t1;
    double from[3], to[3];  // (x_px, y_px, c) at t0 and t1; a frame filled gets the smaller c
    /// Puts the joint on the line in `f` if t0 < f.t < t1; other frames unchanged.
    void apply(BodyFrame& f) const;
  };

  /// `config`: the filter's settings (validated by GestureClassifier).
  explicit LandmarkFilter(const GestureConfig& config) : cfg_(config) {}
  /// Filters `raw` (frames in increasing time) into `out` (every joint, t,
  /// measured bits), `scale_px` being the body's shoulder width (px; no joint
  /// is accepted while it is unknown).
  void filter(const BodyFrame& raw, double scale_px, BodyFrame& out);
  /// The gaps the last filter() call closed (at most one per joint).
  int n_bridges() const { return n_bridges_; }
  const Bridge& bridge(int i) const { return bridges_[i]; }
  void reset();

 private:
  struct Axis {  // One Euro state of one coordinate
    double x = 0, dx = 0;
  };
  struct JointTrack {
    Axis ax[2];
    bool live = false;    // the filter holds a position
    double last_t = 0;    // time of the last accepted measurement
    double c = 0;         // its confidence
    bool held = false;    // a jump waiting for confirmation
    double held_t = 0;    // since (s)
    double held_xy[2] = {0, 0};
  };
  void impute_hanging_wrist(const BodyFrame& raw, int arm, double scale_px, BodyFrame& out) const;
  GestureConfig cfg_;
  JointTrack tracks_[body25::kNumJoints];
  double last_frame_t_ = 0;  // time of the previous frame filtered
  Bridge bridges_[body25::kNumJoints];
  int n_bridges_ = 0;
};

}  // namespace hri_intent
