// The dynamic gesture detector (thesis Sec. 3.4): gated motion, segmentation
// by acceleration extrema, segment angles, segment labels, HMM bank, and a
// per-person streaming detector. One header per part:
//   gesture_config.hpp      GestureConfig
//   body_frame.hpp          BodyFrame, body_scale_px
//   gesture_classifier.hpp  segments, HMM decision, kinematic rules (GestureClassifier)
//   landmark_filter.hpp     One Euro filtering of the joints (LandmarkFilter)
//   gesture_stream.hpp      the streaming detector (GestureStream)
#pragma once

#include "hri_intent/body_frame.hpp"
#include "hri_intent/gesture_classifier.hpp"
#include "hri_intent/gesture_config.hpp"
#include "hri_intent/gesture_stream.hpp"
#include "hri_intent/landmark_filter.hpp"
