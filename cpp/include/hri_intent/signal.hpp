// 1-D signal kernels of the gesture segmentation (thesis Sec. 3.4.2, steps 4-6).
#pragma once

#include <string>
#include <vector>

#include "hri_intent/common.hpp"

namespace hri_intent {

/// Smoothing windows of the SciPy-cookbook `smooth` recipe (numpy definitions).
enum class Window { Flat, Hanning, Hamming, Bartlett, Blackman };
Window parse_window(const std::string& name);  ///< "flat", "hanning", ... @throws InvalidArgument

/// numpy.ones / hanning / hamming / bartlett / blackman of length n (n >= 1).
std::vector<double> window_weights(Window w, int n);

/// The cookbook recipe exactly: pad x with reflected copies
/// s = [x[n-1:0:-1], x, x[-2:-n-1:-1]] (window length n), convolve with the
/// normalised window, mode 'valid'. The output has len(x) + n - 1 samples and
/// is shifted by (n - 1) / 2 against x; n < 3 returns x unchanged.
/// @throws InvalidArgument if len(x) < n (the recipe needs the reflection).
std::vector<double> smooth_cookbook(const std::vector<double>& x, int n, Window w);

/// The same smoothing aligned with x (len(x) samples): sample i is the
/// window centred on x[i]; an even n is raised to n + 1 and n is capped at
/// len(x) (odd), so short signals are still smoothed.
std::vector<double> smooth_centered(const std::vector<double>& x, int n, Window w);

/// Strict local maxima / minima, as scipy.signal.argrelextrema(x, np.greater /
/// np.less) with order 1: x[i] > x[i-1] and x[i] > x[i+1]; the ends never count.
std::vector<int> local_maxima(const std::vector<double>& x);
std::vector<int> local_minima(const std::vector<double>& x);

/// Segment boundaries [begin, min, min, ..., end] of a smoothed motion signal
/// (eq. 3.30: one local maximum per segment, consecutive segments meet at the
/// local minimum between their maxima). Returns the (start, end) frame pairs,
/// one per local maximum; a signal with no maximum gives no segment.
/// Two maxima with no strict minimum between them are one movement, unless
/// `split_at_rest` and the signal rests at exactly 0 between them (the gated
/// motion of a still joint): then they split in the middle of that rest.
std::vector<std::pair<int, int>> segments_from_extrema(const std::vector<double>& x, bool split_at_rest = false);

}  // namespace hri_intent
