// The peak of a noisy curve as the largest mean over a window of its abscissa (the direct shear
// report's smoothed peak, docs/CONFIG.md `peak_window_mm`). The largest single sample of a DEM
// shear curve is its largest fluctuation; a window mean is the steady part of it.
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

namespace dem::cases {

struct WindowPeak {
  double mean = std::nan("");  // the largest window mean of y; NaN if no window fits in the curve
  std::size_t first = 0, last = 0;  // its samples, [first, last]
};

// x non-decreasing. A window holds the samples with x in [x_end - width, x_end] for an end sample
// whose x_end - width >= x[0] (only whole windows count); width 0 gives the largest sample.
inline WindowPeak windowed_peak(const std::vector<double>& x, const std::vector<double>& y, double width) {
  WindowPeak best;
  double sum = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    sum += y[i];
    while (x[j] < x[i] - width) sum -= y[j++];
    if (x[i] - width < x[0]) continue;
    const double mean = sum / static_cast<double>(i - j + 1);
    if (!(mean <= best.mean)) best = {mean, j, i};  // also takes the first one (best.mean NaN)
  }
  return best;
}

// The mean of v over the samples [p.first, p.last] of a window peak; NaN if there is none.
inline double window_mean(const std::vector<double>& v, const WindowPeak& p) {
  if (std::isnan(p.mean)) return std::nan("");
  double s = 0.0;
  for (std::size_t i = p.first; i <= p.last; ++i) s += v[i];
  return s / static_cast<double>(p.last - p.first + 1);
}

}  // namespace dem::cases
