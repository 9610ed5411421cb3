// The smoothed peak of the direct shear report (cases/curve_window.hpp): by hand on a short
// curve, width 0 as the largest sample, only whole windows, unevenly spaced x, and a noisy
// plateau whose single-sample peak is its noise but whose window peak is the plateau.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "cases/curve_window.hpp"

using dem::cases::window_mean;
using dem::cases::windowed_peak;

TEST_CASE("windowed_peak: by hand", "[curve_window]") {
  const std::vector<double> x{0, 1, 2, 3, 4, 5}, y{0, 5, 1, 4, 4, 0};
  // Width 1: windows {x-1..x} hold two samples: means 2.5, 3, 2.5, 4, 2. Best [3, 4].
  const auto p = windowed_peak(x, y, 1.0);
  CHECK(p.mean == 4.0);
  CHECK(p.first == 3);
  CHECK(p.last == 4);
  CHECK(window_mean(x, p) == 3.5);
  // Width 2: three samples: 2, 10/3, 3, 8/3; the first window is [0, 2].
  const auto q = windowed_peak(x, y, 2.0);
  CHECK(q.mean == Approx(10.0 / 3.0));
  CHECK(q.first == 1);
  CHECK(q.last == 3);
}

TEST_CASE("windowed_peak: width 0 is the largest sample, the first of equal ones", "[curve_window]") {
  const std::vector<double> x{0, 1, 2, 3}, y{1, 7, 7, 2};
  const auto p = windowed_peak(x, y, 0.0);
  CHECK(p.mean == 7.0);
  CHECK(p.first == 1);
  CHECK(p.last == 1);
}

TEST_CASE("windowed_peak: only whole windows, and none in a short curve", "[curve_window]") {
  // The spike at x = 0.5 lies within the first unit of x, where no whole window ends.
  const std::vector<double> x{0, 0.5, 1.5, 2.5}, y{0, 100, 1, 1};
  const auto p = windowed_peak(x, y, 1.0);
  CHECK(p.first == 1);  // the window ending at x = 1.5 reaches back to 0.5
  CHECK(p.mean == 50.5);
  const auto none = windowed_peak(x, y, 3.0);
  CHECK(std::isnan(none.mean));
  CHECK(std::isnan(window_mean(y, none)));
  CHECK(std::isnan(windowed_peak({}, {}, 1.0).mean));
}

TEST_CASE("windowed_peak: unevenly spaced samples (the slide's ramp)", "[curve_window]") {
  // Samples close together early (slow ramp), far apart later; y = x: the best window is the last.
  std::vector<double> x, y;
  for (double v = 0.0; v < 1.0; v += 0.01) x.push_back(v), y.push_back(v);
  for (double v = 1.0; v <= 5.0 + 1e-12; v += 0.5) x.push_back(v), y.push_back(v);
  const auto p = windowed_peak(x, y, 1.0);
  CHECK(p.last == x.size() - 1);
  CHECK(x[p.first] == Approx(4.0));
  CHECK(p.mean == Approx(4.5));  // samples 4.0, 4.5, 5.0
}

TEST_CASE("windowed_peak: a noisy plateau", "[curve_window]") {
  // tau = 20 (1 - exp(-d/2)) + noise of 2 (uniform, |noise| <= 2) on 0..40 mm every 0.01 mm: the
  // largest sample is up to 2 above the plateau; a 1 mm window mean (100 samples) is within 0.5.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> noise(-2.0, 2.0);
  std::vector<double> d, tau;
  for (int i = 0; i <= 4000; ++i) d.push_back(0.01 * i), tau.push_back(20.0 * (1.0 - std::exp(-0.005 * i)) + noise(rng));
  const auto raw = windowed_peak(d, tau, 0.0);
  const auto smooth = windowed_peak(d, tau, 1.0);
  CHECK(raw.mean > 21.5);
  CHECK(std::abs(smooth.mean - 20.0) < 0.5);
  CHECK(window_mean(d, smooth) > 10.0);  // on the plateau, not on the rise
}
