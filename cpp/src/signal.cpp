#include "hri_intent/signal.hpp"

#include <cmath>

namespace hri_intent {

Window parse_window(const std::string& s) {
  if (s == "flat") return Window::Flat;
  if (s == "hanning") return Window::Hanning;
  if (s == "hamming") return Window::Hamming;
  if (s == "bartlett") return Window::Bartlett;
  if (s == "blackman") return Window::Blackman;
  throw InvalidArgument("window must be one of flat, hanning, hamming, bartlett, blackman; got '" + s + "'");
}

std::vector<double> window_weights(Window w, int n) {
  if (n < 1) throw InvalidArgument("window length must be >= 1");
  std::vector<double> out(n, 1.0);
  if (n == 1 || w == Window::Flat) return out;
  const double m = n - 1;
  for (int i = 0; i < n; ++i) {
    const double c = w == Window::Bartlett ? 0.0 : std::cos(2 * kPi * i / m);
    switch (w) {
      case Window::Hanning: out[i] = 0.5 - 0.5 * c; break;
      case Window::Hamming: out[i] = 0.54 - 0.46 * c; break;
      case Window::Bartlett: out[i] = 2.0 / m * (m / 2.0 - std::abs(i - m / 2.0)); break;
      case Window::Blackman: out[i] = 0.42 - 0.5 * c + 0.08 * std::cos(4 * kPi * i / m); break;
      case Window::Flat: break;
    }
  }
  return out;
}

// The window's weights divided by their sum.
static std::vector<double> normalised_window(Window w, int n) {
  std::vector<double> wts = window_weights(w, n);
  double sum = 0;
  for (double v : wts) sum += v;
  // Bartlett's end weights are 0; a 1- or 2-point Bartlett would sum to 0.
  if (!(sum > 0)) throw InvalidArgument("smoothing window has zero weight; use a longer window");
  for (double& v : wts) v /= sum;
  return wts;
}

// numpy.convolve(w, s, 'valid')[k] = sum_j w[j] * s[k + n - 1 - j] for k in
// [k0, k1), s being x with n - 1 samples reflected at each end (the SciPy
// cookbook's padding): s[p] = x[n - 1 - p] before x, x[2 N + n - 3 - p] after.
// s is laid out once (N + 2 n - 2 samples) so that the taps read it without a
// branch; the sums run over j in the same order as numpy's.
static std::vector<double> convolve_reflected(const std::vector<double>& x, int n, Window w, int k0, int k1) {
  const int N = static_cast<int>(x.size());
  const std::vector<double> wts = normalised_window(w, n);
  std::vector<double> s(static_cast<size_t>(N) + 2 * (n - 1));
  for (int p = 0; p < static_cast<int>(s.size()); ++p)
    s[p] = p < n - 1 ? x[n - 1 - p] : p < N + n - 1 ? x[p - (n - 1)] : x[2 * N + n - 3 - p];
  std::vector<double> y(k1 - k0);
  for (int k = k0; k < k1; ++k) {
    const double* sk = s.data() + k + n - 1;
    double acc = 0;
    for (int j = 0; j < n; ++j) acc += wts[j] * sk[-j];
    y[k - k0] = acc;
  }
  return y;
}

std::vector<double> smooth_cookbook(const std::vector<double>& x, int n, Window w) {
  if (n < 3) return x;
  if (static_cast<int>(x.size()) < n)
    throw InvalidArgument("smooth: the signal must be at least as long as the window");
  return convolve_reflected(x, n, w, 0, static_cast<int>(x.size()) + n - 1);
}

std::vector<double> smooth_centered(const std::vector<double>& x, int n, Window w) {
  const int N = static_cast<int>(x.size());
  if (n % 2 == 0) ++n;
  if (n > N) n = N % 2 ? N : N - 1;
  if (n < 3) return x;
  const int off = (n - 1) / 2;
  return convolve_reflected(x, n, w, off, off + N);
}

std::vector<int> local_maxima(const std::vector<double>& x) {
  std::vector<int> out;
  for (size_t i = 1; i + 1 < x.size(); ++i)
    if (x[i] > x[i - 1] && x[i] > x[i + 1]) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> local_minima(const std::vector<double>& x) {
  std::vector<int> out;
  for (size_t i = 1; i + 1 < x.size(); ++i)
    if (x[i] < x[i - 1] && x[i] < x[i + 1]) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<std::pair<int, int>> segments_from_extrema(const std::vector<double>& x, bool split_at_rest) {
  std::vector<std::pair<int, int>> out;
  const std::vector<int> maxima = local_maxima(x);
  if (maxima.empty()) return out;
  const std::vector<int> minima = local_minima(x);
  int start = 0;
  size_t mi = 0;
  for (size_t k = 0; k < maxima.size(); ++k) {
    int end = static_cast<int>(x.size()) - 1;
    if (k + 1 < maxima.size()) {
      // the deepest local minimum between this maximum and the next
      int best = -1;
      for (; mi < minima.size() && minima[mi] < maxima[k + 1]; ++mi)
        if (minima[mi] > maxima[k] && (best < 0 || x[minima[mi]] < x[best])) best = minima[mi];
      if (best < 0 && split_at_rest) {
        // No strict minimum: a run at rest (exactly 0, the gate's floor)
        // still separates two movements; cut in its middle.
        int z0 = -1, z1 = -1;
        for (int i = maxima[k] + 1; i < maxima[k + 1]; ++i)
          if (x[i] == 0.0) {
            if (z0 < 0) z0 = i;
            z1 = i;
          } else if (z0 >= 0) {
            break;
          }
        if (z0 >= 0) best = (z0 + z1) / 2;
      }
      if (best < 0) continue;  // plateau above rest between maxima: same movement
      end = best;
    }
    out.emplace_back(start, end);
    start = end;
  }
  return out;
}

}  // namespace hri_intent
