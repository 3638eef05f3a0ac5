// Gesture kernels: smoothing, extrema, segments, discrete HMMs.
#include <array>

#include "common.hpp"
#include "hri_intent/gesture.hpp"
#include "hri_intent/hmm.hpp"
#include "hri_intent/signal.hpp"

namespace hri_intent::bind {

namespace {
std::vector<double> to_vec(const DArray& a, const char* name) {
  require(a.ndim() == 1, std::string(name) + ": expected a 1-D array");
  return std::vector<double>(a.data(), a.data() + a.shape(0));
}

std::vector<int> to_symbols(const py::array_t<long long, py::array::c_style | py::array::forcecast>& a) {
  require(a.ndim() == 1 || (a.ndim() == 2 && a.shape(1) == 1), "observations: expected shape (T,) or (T, 1)");
  std::vector<int> out(a.data(), a.data() + a.shape(0));
  return out;
}
AngleConvention parse_angles(const std::string& s) {
  if (s == "published") return AngleConvention::Published;
  if (s == "geometric") return AngleConvention::Geometric;
  throw InvalidArgument("angle convention must be 'published' or 'geometric', got '" + s + "'");
}
const char* angles_name(AngleConvention a) { return a == AngleConvention::Published ? "published" : "geometric"; }
const char* window_name(Window w) {
  static const char* kNames[] = {"flat", "hanning", "hamming", "bartlett", "blackman"};  // Window's order
  return kNames[static_cast<int>(w)];
}

std::vector<BodyFrame> to_frames(const DArray& t, const DArray& joints) {
  require(t.ndim() == 1, "t: expected shape (n,)");
  require(joints.ndim() == 3 && joints.shape(0) == t.shape(0) && joints.shape(1) == 25 && joints.shape(2) == 3,
          "joints: expected shape (n, 25, 3) matching t");
  std::vector<BodyFrame> f(t.shape(0));
  for (py::ssize_t i = 0; i < t.shape(0); ++i) {
    f[i].t = t.data()[i];
    std::copy(joints.data() + 75 * i, joints.data() + 75 * (i + 1), f[i].joints);
  }
  return f;
}

}  // namespace

py::dict gesture_result_dict(const GestureResult& r) {
  py::dict d;
  d["model"] = r.model;
  d["start_s"] = r.start_s;
  d["end_s"] = r.end_s;
  d["log_likelihoods"] = r.log_likelihoods;
  d["margin"] = r.margin;
  d["hmm_model"] = r.hmm_model;
  // The greeting cue that decided it (GreetingCue): "wave_swing", "hands_joined", or None (the bank).
  switch (r.cue) {
    case GreetingCue::WaveRight:
    case GreetingCue::WaveLeft: d["cue"] = "wave_swing"; break;
    case GreetingCue::Pray: d["cue"] = "hands_joined"; break;
    default: d["cue"] = py::none();
  }
  py::list segs;
  for (const auto& s : r.segments) {
    py::dict g;
    g["begin"] = s.begin;
    g["end"] = s.end;
    g["parts"] = s.parts;
    g["angles_deg"] = std::vector<double>(s.angles, s.angles + 5);
    g["label"] = s.label;
    segs.append(g);
  }
  d["segments"] = segs;
  return d;
}

void bind_gesture(py::module_& m) {
#ifdef HRI_INTENT_BENCH_HOOKS
  m.def(
      "_bench_gesture_classify",
      [](const GestureClassifier& c, const DArray& t, const DArray& j, int number, int repeat) {
        const auto f = to_frames(t, j);
        py::gil_scoped_release release;
        volatile int sink = 0;
        return bench_median_us([&] { sink = sink + c.classify(f).model; }, number, repeat);
      },
      py::arg("classifier"), py::arg("t"), py::arg("joints"), py::arg("number") = 1000, py::arg("repeat") = 7,
      "Benchmark: median microseconds of GestureClassifier.classify timed in C++.");
#endif
  m.def(
      "window_weights", [](const std::string& w, int n) { return window_weights(parse_window(w), n); },
      py::arg("window"), py::arg("n"));
  m.def(
      "smooth_cookbook",
      [](const DArray& x, int n, const std::string& w) { return smooth_cookbook(to_vec(x, "x"), n, parse_window(w)); },
      py::arg("x"), py::arg("window_len"), py::arg("window") = "bartlett",
      "SciPy-cookbook smooth(): reflect-padded, normalised-window convolution (len(x) + n - 1 samples).");
  m.def(
      "smooth_centered",
      [](const DArray& x, int n, const std::string& w) { return smooth_centered(to_vec(x, "x"), n, parse_window(w)); },
      py::arg("x"), py::arg("window_len"), py::arg("window") = "bartlett",
      "Smoothing aligned with x (len(x) samples).");
  m.def("local_maxima", [](const DArray& x) { return local_maxima(to_vec(x, "x")); }, py::arg("x"));
  m.def("local_minima", [](const DArray& x) { return local_minima(to_vec(x, "x")); }, py::arg("x"));
  m.def(
      "segments_from_extrema",
      [](const DArray& x, bool split_at_rest) { return segments_from_extrema(to_vec(x, "x"), split_at_rest); },
      py::arg("x"), py::arg("split_at_rest") = false,
      "(start, end) frame pairs, one per local maximum, split at the deepest minimum between maxima "
      "(or, with split_at_rest, in the middle of a run of exact zeros between them).");

  py::class_<DiscreteHmm>(m, "DiscreteHmm", "Categorical HMM in log space (hmmlearn CategoricalHMM parameters)")
      .def(py::init([](const std::vector<double>& start, const DArray& trans, const DArray& emission) {
             return DiscreteHmm(start, matrix(trans, "transmat"), matrix(emission, "emissionprob"));
           }),
           py::arg("startprob"), py::arg("transmat"), py::arg("emissionprob"))
      .def_property_readonly("n_states", &DiscreteHmm::n_states)
      .def_property_readonly("n_symbols", &DiscreteHmm::n_symbols)
      .def(
          "score",
          [](const DiscreteHmm& h, const py::array_t<long long, py::array::c_style | py::array::forcecast>& obs) {
            const std::vector<int> o = to_symbols(obs);
            return h.log_likelihood(o.data(), static_cast<int>(o.size()));
          },
          py::arg("obs"), "Forward log-likelihood (hmmlearn score).")
      .def(
          "decode",
          [](const DiscreteHmm& h, const py::array_t<long long, py::array::c_style | py::array::forcecast>& obs) {
            const std::vector<int> o = to_symbols(obs);
            std::vector<int> path(o.size());
            const double lp = h.viterbi(o.data(), static_cast<int>(o.size()), path.data());
            return py::make_tuple(lp, py::array_t<int>(path.size(), path.data()));
          },
          py::arg("obs"), "(log probability of the best path, state path) (hmmlearn decode, viterbi).");

  m.def(
      "segment_angles",
      [](const DArray& jb, const DArray& je, unsigned parts, const std::string& conv) {
        require(jb.ndim() == 2 && jb.shape(0) == 25 && jb.shape(1) == 3 && je.ndim() == 2 && je.shape(0) == 25 &&
                    je.shape(1) == 3,
                "joints: expected two (25, 3) arrays");
        std::vector<double> out(5);
        segment_angles(jb.data(), je.data(), parts, parse_angles(conv), out.data());
        return out;
      },
      py::arg("joints_begin"), py::arg("joints_end"), py::arg("parts"), py::arg("convention") = "published",
      "[theta1, theta2, phi1, phi2, lambda] in degrees; parts: 1 right arm, 2 left arm, 4 trunk.");
  m.attr("PART_RIGHT_ARM") = int(kRightArm);
  m.attr("PART_LEFT_ARM") = int(kLeftArm);
  m.attr("PART_TRUNK") = int(kTrunk);

  py::class_<GestureConfig>(m, "GestureConfig")
      .def(py::init<>())
      .def_readwrite("thesis_compatible", &GestureConfig::thesis_compatible)
      .def_readwrite("filter_min_cutoff_hz", &GestureConfig::filter_min_cutoff_hz)
      .def_readwrite("filter_beta", &GestureConfig::filter_beta)
      .def_readwrite("filter_d_cutoff_hz", &GestureConfig::filter_d_cutoff_hz)
      .def_readwrite("filter_full_confidence", &GestureConfig::filter_full_confidence)
      .def_readwrite("jump_bw", &GestureConfig::jump_bw)
      .def_readwrite("jump_bw_per_s", &GestureConfig::jump_bw_per_s)
      .def_readwrite("max_gap_s", &GestureConfig::max_gap_s)
      .def_readwrite("speed_span_s", &GestureConfig::speed_span_s)
      .def_readwrite("gate_close_fraction", &GestureConfig::gate_close_fraction)
      .def_readwrite("min_move_bw", &GestureConfig::min_move_bw)
      .def_readwrite("hold_s", &GestureConfig::hold_s)
      .def_readwrite("wave_swings", &GestureConfig::wave_swings)
      .def_readwrite("gate_px", &GestureConfig::gate_px)
      .def_readwrite("trunk_gate_px", &GestureConfig::trunk_gate_px)
      .def_readwrite("thesis_dt_s", &GestureConfig::thesis_dt_s)
      .def_readwrite("gate_bw_per_s", &GestureConfig::gate_bw_per_s)
      .def_readwrite("trunk_gate_bw_per_s", &GestureConfig::trunk_gate_bw_per_s)
      .def_readwrite("still_end_s", &GestureConfig::still_end_s)
      .def_readwrite("still_end_raised_s", &GestureConfig::still_end_raised_s)
      .def_readwrite("ignore_lowering", &GestureConfig::ignore_lowering)
      .def_readwrite("wave_hand_above_shoulder_bw", &GestureConfig::wave_hand_above_shoulder_bw)
      .def_readwrite("wave_min_swing_bw", &GestureConfig::wave_min_swing_bw)
      .def_readwrite("wave_min_turns", &GestureConfig::wave_min_turns)
      .def_readwrite("wave_min_half_period_s", &GestureConfig::wave_min_half_period_s)
      .def_readwrite("wave_max_half_period_s", &GestureConfig::wave_max_half_period_s)
      .def_readwrite("pray_hold_s", &GestureConfig::pray_hold_s)
      .def_readwrite("handshake_other_hand_below_shoulder_bw", &GestureConfig::handshake_other_hand_below_shoulder_bw)
      .def_readwrite("max_gesture_s", &GestureConfig::max_gesture_s)
      .def_readwrite("max_frames", &GestureConfig::max_frames)
      .def_property(
          "window", [](const GestureConfig& c) { return window_name(c.window); },
          [](GestureConfig& c, const std::string& w) { c.window = parse_window(w); })
      .def_readwrite("window_s", &GestureConfig::window_s)
      .def_readwrite("window_frames", &GestureConfig::window_frames)
      .def_readwrite("min_segment_bw", &GestureConfig::min_segment_bw)
      .def_property(
          "angles", [](const GestureConfig& c) { return angles_name(c.angles); },
          [](GestureConfig& c, const std::string& a) { c.angles = parse_angles(a); })
      .def_readwrite("reject_margin", &GestureConfig::reject_margin)
      .def_readwrite("min_loglik_per_symbol", &GestureConfig::min_loglik_per_symbol)
      .def_readwrite("split_penalty", &GestureConfig::split_penalty);

  py::class_<GestureClassifier>(m, "GestureClassifier", "Segment classifier + HMM bank for finished gestures")
      .def(py::init([](const py::object& seg, const std::vector<DiscreteHmm>& models, int none, int end_symbol,
                       const GestureConfig& cfg, const std::vector<std::array<int, 3>>& rules,
                       const std::vector<std::string>& names, bool collapse_repeats) {
             std::vector<HighHandRule> hr;
             for (const auto& r : rules) hr.push_back({r[0], r[1], r[2]});
             return GestureClassifier(to_classifier(seg, "segment_classifier"), models, none, end_symbol, cfg, hr,
                                      names, collapse_repeats);
           }),
           py::arg("segment_classifier"), py::arg("models"), py::arg("no_gesture_index"), py::arg("end_symbol"),
           py::arg("config"), py::arg("high_hand_rules") = std::vector<std::array<int, 3>>{},
           py::arg("model_names") = std::vector<std::string>{}, py::arg("collapse_repeats") = true,
           "high_hand_rules: (from_model, to_model, arm 0=right 1=left) applied when the arm's hand rose above "
           "config.wave_hand_above_shoulder_bw; model_names: the models' gesture names (handshake_right, ..., bow, "
           "pray), which turn on the default mode's structure checks; collapse_repeats: immediate label repeats "
           "are one symbol, as the models were trained")
      .def(
          "classify",
          [](const GestureClassifier& c, const DArray& t, const DArray& j) {
            const auto f = to_frames(t, j);
            GestureResult r;
            {
              py::gil_scoped_release release;
              r = c.classify(f);
            }
            return gesture_result_dict(r);
          },
          py::arg("t"), py::arg("joints"), "Classify one finished gesture (frames in time order).")
      .def(
          "classify_all",
          [](const GestureClassifier& c, const DArray& t, const DArray& j) {
            const auto f = to_frames(t, j);
            std::vector<GestureResult> rs;
            {
              py::gil_scoped_release release;
              rs = c.classify_all(f);
            }
            py::list out;
            for (const auto& r : rs) out.append(gesture_result_dict(r));
            return out;
          },
          py::arg("t"), py::arg("joints"), "All gestures of one finished movement (label sequence split by the bank).")
      .def(
          "classify_labels",
          [](const GestureClassifier& c, const std::vector<int>& labels) {
            return gesture_result_dict(c.classify_labels(labels));
          },
          py::arg("labels"));

  py::class_<GestureStream>(m, "GestureStream", "Per-person streaming gesture detector")
      .def(py::init<const GestureClassifier*>(), py::arg("classifier"), py::keep_alive<1, 2>())
      .def(
          "feed",
          [](GestureStream& s, double t, const DArray& joints) {
            require(joints.ndim() == 2 && joints.shape(0) == 25 && joints.shape(1) == 3,
                    "joints: expected shape (25, 3)");
            BodyFrame f;
            f.t = t;
            std::copy(joints.data(), joints.data() + 75, f.joints);
            std::vector<GestureResult> rs;
            py::list out;
            if (s.feed(f, rs))
              for (const auto& r : rs) out.append(gesture_result_dict(r));
            return out;
          },
          py::arg("t"), py::arg("joints"),
          "Feed one frame; returns the gestures of a movement that just ended (often []).")
      .def(
          "feed_many",
          [](GestureStream& s, const DArray& t, const DArray& joints) {
            const auto frames = to_frames(t, joints);
            std::vector<GestureResult> found;
            {
              py::gil_scoped_release release;
              std::vector<GestureResult> rs;
              for (const auto& f : frames)
                if (s.feed(f, rs)) found.insert(found.end(), rs.begin(), rs.end());
            }
            py::list out;
            for (const auto& r : found) out.append(gesture_result_dict(r));
            return out;
          },
          py::arg("t"), py::arg("joints"), "Feed a whole recording; returns the gestures that ended.")
      .def("flush",
           [](GestureStream& s) {
             std::vector<GestureResult> rs;
             py::list out;
             if (s.flush(rs))
               for (const auto& r : rs) out.append(gesture_result_dict(r));
             return out;
           })
      .def("reset", &GestureStream::reset)
      .def_property_readonly("recording", &GestureStream::recording)
      .def_property_readonly("skipped_frames", &GestureStream::skipped_frames)
      .def_property_readonly("peak_buffered_frames", &GestureStream::peak_buffered_frames)
      .def_property_readonly(
          "last_filtered",
          [](const GestureStream& s) { return py::array_t<double>({25, 3}, s.last_filtered().joints); },
          "The last frame's joints after filtering (25, 3); missing joints (0, 0, 0).")
      .def_property_readonly(
          "movement",
          [](const GestureStream& s) {
            const auto& m = s.movement();
            py::array_t<double> t(static_cast<py::ssize_t>(m.size()));
            py::array_t<double> j({static_cast<py::ssize_t>(m.size()), py::ssize_t{25}, py::ssize_t{3}});
            for (size_t i = 0; i < m.size(); ++i) {
              t.mutable_at(i) = m[i].t;
              std::copy(m[i].joints, m[i].joints + 75, j.mutable_data(i));
            }
            return py::make_tuple(t, j);
          },
          "The movement in progress as kept (filtered, gaps bridged): (t (n,), joints (n, 25, 3)).");
}

}  // namespace hri_intent::bind
