// Contact fabric (core/fabric, MODELS.md f.1 and f.2; paper eqs 7-12). 2D: a single contact worked
// by hand; synthetic sets whose normal density and forces follow eqs 7, 9, 10 with known
// coefficients (several sets, directions near 0 and pi, a_t = 0, out-of-plane normals); isotropy;
// centrosymmetry (bitwise); order independence; rotation about y; bin sums against least squares
// and the fabric tensor, with and without empty bins; the section mode; empty input and bad
// arguments. 3D: a single contact by hand; a sphere grid with a known fabric tensor and known
// normal- and tangential-force tensors; isotropy; tr a = 0, tr zeta = 0; centrosymmetry.
#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/fabric.hpp"

using namespace dem::core;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Difference of two directions modulo pi, in [-pi/2, pi/2].
double angle_diff(double a, double b) { return std::remainder(a - b, kPi); }

// Coefficients of eqs 7, 9, 10 that a synthetic set is built from.
struct Params {
  double a_c, th_c, a_n, th_n, a_t, th_t;
};

// theta = F^-1(u) for the density (1/2pi)[1 + a cos 2(theta - th)] on [0, 2pi), by bisection to
// the last bit: F(theta) = (1/2pi)[theta + (a/2)(sin 2(theta - th) + sin 2th)], increasing for a<1.
double inverse_cdf(double u, double a, double th) {
  double lo = 0.0, hi = 2.0 * kPi;
  for (int it = 0; it < 200 && hi - lo > 0.0; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const double f =
        (mid + 0.5 * a * (std::sin(2.0 * (mid - th)) + std::sin(2.0 * th))) / (2 * kPi);
    (f < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// m contacts at theta_i = F^-1((i + 1/2)/m) (deterministic quantiles of eq 7's density), normal
// force f0 [1 + a_n cos 2(theta - th_n)] (eq 9), signed tangential force -f0 a_t sin 2(theta -
// th_t) (eq 10) along t_p = (-sin theta, 0, cos theta). tilt > 0 tips each normal out of the x-z
// plane by beta_i = tilt sin(0.7 i + 0.3) (same theta; ft stays along t_p, still tangential).
std::vector<FabricContact> synthetic_2d(const Params& p, int m, double f0, double tilt = 0.0) {
  std::vector<FabricContact> out(m);
  for (int i = 0; i < m; ++i) {
    const double th = inverse_cdf((i + 0.5) / m, p.a_c, p.th_c);
    const double beta = tilt * std::sin(0.7 * i + 0.3);
    out[i].normal =
        Vec3(std::cos(beta) * std::cos(th), std::sin(beta), std::cos(beta) * std::sin(th));
    out[i].fn = f0 * (1.0 + p.a_n * std::cos(2.0 * (th - p.th_n)));
    const double s = -f0 * p.a_t * std::sin(2.0 * (th - p.th_t));
    out[i].ft = s * Vec3(-std::sin(th), 0.0, std::cos(th));
  }
  return out;
}

// Every field of two 2D results equal, bit for bit (NaN equal to NaN).
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
void check_same(const Fabric2D& x, const Fabric2D& y) {
  CHECK(x.n == y.n);
  CHECK(x.n_skipped == y.n_skipped);
  CHECK(x.bins.count == y.bins.count);
  CHECK(x.bins.E == y.bins.E);
  CHECK(x.bins.fn == y.bins.fn);
  CHECK(x.bins.ft == y.bins.ft);
  CHECK(same(x.f0, y.f0));
  for (const auto& [u, v] : {std::pair{x.a_c, y.a_c},
                             {x.theta_c, y.theta_c},
                             {x.a_n, y.a_n},
                             {x.theta_n, y.theta_n},
                             {x.a_t, y.a_t},
                             {x.theta_t, y.theta_t},
                             {x.lsq.a_c, y.lsq.a_c},
                             {x.lsq.theta_c, y.lsq.theta_c},
                             {x.lsq.a_n, y.lsq.a_n},
                             {x.lsq.theta_n, y.lsq.theta_n},
                             {x.lsq.a_t, y.lsq.a_t},
                             {x.lsq.theta_t, y.lsq.theta_t},
                             {x.a_c_tensor, y.a_c_tensor},
                             {x.theta_c_tensor, y.theta_c_tensor}})
    CHECK(same(u, v));
}

// a and theta recovered to tol_a, theta to tol_a / (2a) (an error d in (a cos 2theta, a sin 2theta)
// turns 2theta by d / a); theta is not checked when a is below 10 tol_a (then it means nothing).
void check_coefficient(double a, double theta, double a_expect, double th_expect, double tol_a) {
  CAPTURE(a, theta, a_expect, th_expect, tol_a);
  CHECK(std::abs(a - a_expect) <= tol_a);
  CHECK(theta >= 0.0);
  CHECK(theta < kPi);
  if (a_expect > 10.0 * tol_a) CHECK(std::abs(angle_diff(theta, th_expect)) <= tol_a / a_expect);
}

}  // namespace

TEST_CASE("fabric 2d: one contact worked by hand", "[unit][fabric]") {
  // theta = 35 deg (mid-bin 3), fn = 2, f_t . t_p = +1.5.
  const double th = 35.0 * kDeg;
  const FabricContact c{Vec3(std::cos(th), 0.0, std::sin(th)), 2.0,
                        1.5 * Vec3(-std::sin(th), 0.0, std::cos(th))};
  const Fabric2D r = fabric_2d(std::span(&c, 1));
  const double dth = 10.0 * kDeg;
  REQUIRE(r.n == 1);
  REQUIRE(r.bins.centre.size() == 36);
  CHECK(r.bins.width == Approx(dth).epsilon(1e-15));
  CHECK(r.bins.centre[3] == Approx(35.0 * kDeg).epsilon(1e-15));
  for (int k = 0; k < 36; ++k) {
    const bool hit = k == 3 || k == 21;  // theta and its copy at theta + pi
    CAPTURE(k);
    CHECK(r.bins.count[k] == (hit ? 1 : 0));
    CHECK(r.bins.E[k] == Approx(hit ? 1.0 / (2.0 * dth) : 0.0).margin(1e-15));
    CHECK(r.bins.fn[k] == (hit ? 2.0 : 0.0));
    CHECK(r.bins.ft[k] == Approx(hit ? 1.5 : 0.0).margin(1e-15));  // same sign on the copy
  }
  CHECK(r.f0 == 2.0);
  CHECK(r.f0_angular == Approx(2.0 * 2.0 * dth / (2.0 * kPi)));
  // All in two opposite bins: a_c = 2, theta_c = 35 deg. Empty bins count as zero force:
  // a_n = (1/pi f0) * 2 bins * f0 * dth = 2 dth / pi = 1/9; a_t = 1.5 dth / (pi f0) = 1/12 at
  // theta_t = 80 deg (-f0 a_t sin 2(35 - 80 deg) = +f0 a_t, the sign of the contact's +1.5).
  check_coefficient(r.a_c, r.theta_c, 2.0, th, 1e-12);
  check_coefficient(r.a_n, r.theta_n, 1.0 / 9.0, th, 1e-12);
  check_coefficient(r.a_t, r.theta_t, 1.0 / 12.0, 80.0 * kDeg, 1e-12);
  check_coefficient(r.a_c_tensor, r.theta_c_tensor, 2.0, th, 1e-12);
  CHECK(r.phi(0, 0) == Approx(std::cos(th) * std::cos(th)));
  CHECK(r.phi(0, 1) == Approx(std::cos(th) * std::sin(th)));
  CHECK(r.phi(1, 1) == Approx(std::sin(th) * std::sin(th)));
  // Least squares with one occupied bin pair cannot separate the cos and sin parts of the forces.
  check_coefficient(r.lsq.a_c, r.lsq.theta_c, 2.0, th, 1e-12);
  CHECK(std::isnan(r.lsq.a_n));
  CHECK(std::isnan(r.lsq.a_t));
}

TEST_CASE("fabric 2d recovers the coefficients of synthetic sets (eqs 7, 9, 10)",
          "[unit][fabric]") {
  // m = 72000 contacts at deterministic quantiles of eq 7's density.
  // Expected values of the bin-sum method, corrected for the binning: a bin of width D averages
  // cos 2theta to sinc(D) cos 2theta_k, sinc(D) = sin D / D = 0.99493 for D = 10 deg, so
  //   a_c -> sinc(D) a_c exactly (for the density), and a_n, a_t -> sinc(D) a (f0_gen / f0),
  // where f0 is the code's all-contacts mean, f0_gen [1 + (a_c a_n / 2) cos 2(theta_c - theta_n)]
  // (MODELS.md f.1: not the angular mean f0_gen of eq 9, also checked here).
  // Tolerance 5e-4 on a (theta: 5e-4 / 2a), the sum of what remains:
  //  - counts: each of the 36 bin boundaries misplaces at most half a sample of the m, which moves
  //    a_c by at most 2 N_b sin(D) / m * sqrt 2 = 2.5e-4 (seen: <= 3e-5);
  //  - the mean force of a bin is weighted by E inside the bin: a second-harmonic error of order
  //    a_c^2 max(a_n, a_t) D^2 / 12 <= 1.6e-4 for these sets (seen: <= 1.7e-4, not falling with m).
  // Without the sinc correction the error would be 0.005 a (2.4e-3 for a_n = 0.486): caught.
  // The fabric-tensor method has no bins: a_c to 1e-9 (quantile sums of a smooth periodic
  // function converge spectrally; seen 1e-14), and so does f0 (1e-12).
  const double dth = 10.0 * kDeg, sinc = std::sin(dth) / dth;
  const int m = 72000;
  const double f0_gen = 250.0;
  struct Case {
    Params p;
    double tilt;
  };
  const Case cases[] = {
      {{0.3522, 2.7981, 0.4860, 2.9461, 0.2047, 1.3513}, 0.0},  // the paper's peak (Table 1)
      {{0.2433, 2.5832, 0.3603, 2.7537, 0.1109, 1.0217}, 0.5},  // residual; normals out of plane
      {{0.25, 0.02, 0.30, 3.13, 0.10, 0.01}, 0.0},              // directions near 0 and pi
      {{0.10, kPi - 0.01, 0.60, 0.0, 0.0, 0.0}, 0.3},           // a_t = 0, theta at 0 and pi-
      {{0.45, 1.2, 0.15, 0.4, 0.30, kPi - 0.003}, 0.0},
  };
  for (const Case& cs : cases) {
    const Params& p = cs.p;
    CAPTURE(p.a_c, p.th_c, p.a_n, p.th_n, p.a_t, p.th_t, cs.tilt);
    const std::vector<FabricContact> set = synthetic_2d(p, m, f0_gen, cs.tilt);
    const Fabric2D r = fabric_2d(set);
    REQUIRE(r.n == m);
    CHECK(r.n_skipped == 0);
    // Bins: counts sum to 2N, sum E_k dtheta = 1, halves identical.
    std::int64_t total = 0;
    double integral = 0.0;
    for (int k = 0; k < 36; ++k) {
      total += r.bins.count[k];
      integral += r.bins.E[k] * r.bins.width;
      CHECK(r.bins.count[k] == r.bins.count[(k + 18) % 36]);
      CHECK(r.bins.fn[k] == r.bins.fn[(k + 18) % 36]);
      CHECK(r.bins.ft[k] == r.bins.ft[(k + 18) % 36]);
    }
    CHECK(total == 2 * m);
    CHECK(integral == Approx(1.0).epsilon(1e-14));
    const double f0_all = f0_gen * (1.0 + 0.5 * p.a_c * p.a_n * std::cos(2.0 * (p.th_c - p.th_n)));
    CHECK(r.f0 == Approx(f0_all).epsilon(1e-12));
    const double scale = sinc * f0_gen / r.f0;
    check_coefficient(r.a_c, r.theta_c, sinc * p.a_c, p.th_c, 5e-4);
    check_coefficient(r.a_n, r.theta_n, scale * p.a_n, p.th_n, 5e-4);
    check_coefficient(r.a_t, r.theta_t, scale * p.a_t, p.th_t, 5e-4);
    check_coefficient(r.a_c_tensor, r.theta_c_tensor, p.a_c, p.th_c, 1e-9);
    // Every bin holds contacts: least squares equals the bin sums (discrete orthogonality of
    // 1, cos 2theta_k, sin 2theta_k over the 36 centres) up to rounding.
    check_coefficient(r.lsq.a_c, r.lsq.theta_c, r.a_c, r.theta_c, 1e-12);
    check_coefficient(r.lsq.a_n, r.lsq.theta_n, r.a_n, r.theta_n, 1e-12);
    check_coefficient(r.lsq.a_t, r.lsq.theta_t, r.a_t, r.theta_t, 1e-12);
  }
}

TEST_CASE("fabric 2d: bin sums, least squares and the fabric tensor agree on a smooth set",
          "[unit][fabric]") {
  // The three estimates of a_c: bin sums and least squares within rounding (1e-12); the tensor,
  // which has no bins, equals the bin sums divided by sinc(10 deg) within the 2.5e-4 count bound.
  const Params p{0.3, 0.8, 0.4, 1.1, 0.2, 2.0};
  const Fabric2D r = fabric_2d(synthetic_2d(p, 72000, 1.0));
  const double dth = 10.0 * kDeg, sinc = std::sin(dth) / dth;
  CHECK(std::abs(r.lsq.a_c - r.a_c) <= 1e-12);
  CHECK(std::abs(angle_diff(r.lsq.theta_c, r.theta_c)) <= 1e-12);
  CHECK(std::abs(r.a_c_tensor - r.a_c / sinc) <= 2.5e-4);
  CHECK(std::abs(angle_diff(r.theta_c_tensor, r.theta_c)) <= 2.5e-4 / (2.0 * p.a_c));
  // A coarser binning (30 deg, sinc = 0.955) attenuates more, by the same rule.
  const Fabric2D c = fabric_2d(synthetic_2d(p, 72000, 1.0), 30.0);
  REQUIRE(c.bins.centre.size() == 12);
  const double sinc30 = std::sin(30.0 * kDeg) / (30.0 * kDeg);
  CHECK(std::abs(c.a_c - sinc30 * p.a_c) <= 2.5e-4);
  CHECK(std::abs(c.a_c_tensor - r.a_c_tensor) == 0.0);
}

TEST_CASE("fabric 2d: with empty bins least squares fits the occupied bins, bin sums read zeros",
          "[unit][fabric]") {
  // Contacts only at 6 bin centres, 5 + 30 j deg (2 theta 60 deg apart, so the all-contacts mean
  // is f0_gen), 50 contacts each, forces exactly on eqs 9 and 10 there. Least squares recovers
  // a_n, a_t to rounding; the bin sums take the 24 empty bins as zero force and give a/3
  // (12 occupied bins of 36: (1/pi f0) f0 a dth 12/2 = a/3) at the right angle.
  const double a_n = 0.4, th_n = 1.0, a_t = 0.25, th_t = 2.2, f0 = 10.0;
  std::vector<FabricContact> set;
  for (int i = 0; i < 300; ++i) {
    const double th = (5.0 + 30.0 * (i % 6)) * kDeg;
    const double s = -f0 * a_t * std::sin(2.0 * (th - th_t));
    set.push_back({Vec3(std::cos(th), 0.0, std::sin(th)),
                   f0 * (1.0 + a_n * std::cos(2.0 * (th - th_n))),
                   s * Vec3(-std::sin(th), 0.0, std::cos(th))});
  }
  const Fabric2D r = fabric_2d(set);
  CHECK(r.f0 == Approx(f0).epsilon(1e-13));
  check_coefficient(r.lsq.a_n, r.lsq.theta_n, a_n, th_n, 1e-12);
  check_coefficient(r.lsq.a_t, r.lsq.theta_t, a_t, th_t, 1e-12);
  check_coefficient(r.a_n, r.theta_n, a_n / 3.0, th_n, 1e-12);
  check_coefficient(r.a_t, r.theta_t, a_t / 3.0, th_t, 1e-12);
  // E: every bin is a data point (zero where empty), so both methods agree.
  check_coefficient(r.lsq.a_c, r.lsq.theta_c, r.a_c, r.theta_c, 1e-12);
  CHECK(r.a_c < 1e-12);  // six directions 60 deg apart in 2 theta: no second harmonic
}

TEST_CASE("fabric 2d of an isotropic set is isotropic", "[unit][fabric]") {
  // Synthetic with all a = 0: counts differ from uniform by rounding only (a_c <= 2.5e-4, see the
  // count bound above); fn is the same for every contact (a_n at rounding), ft = 0 (a_t = 0).
  const Fabric2D r = fabric_2d(synthetic_2d({0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, 72000, 3.0));
  CHECK(r.a_c <= 2.5e-4);
  CHECK(r.a_n <= 1e-12);
  CHECK(r.a_t == 0.0);
  CHECK(r.theta_t == 0.0);  // a direction of nothing: 0 by convention (not pi/2 from a -0)
  CHECK(r.a_c_tensor <= 1e-12);
  CHECK(r.f0 == Approx(3.0).epsilon(1e-14));
  CHECK(r.f0_angular == Approx(3.0).epsilon(1e-14));
  // Normals of a 3D isotropic set (equal-area rings in z, uniform azimuth) project to a uniform
  // theta; tangential forces along y have no in-plane part.
  std::vector<FabricContact> set;
  const int rings = 300, per_ring = 40;
  for (int j = 0; j < rings; ++j) {
    const double z = -1.0 + (2.0 * j + 1.0) / rings, rho = std::sqrt(1.0 - z * z);
    for (int k = 0; k < per_ring; ++k) {
      const double psi = 2.0 * kPi * (k + 0.5 + 0.618 * j) / per_ring;
      set.push_back({Vec3(rho * std::cos(psi), rho * std::sin(psi), z), 1.0, Vec3(0.0, 0.7, 0.0)});
    }
  }
  const Fabric2D s = fabric_2d(set);
  // 12000 contacts whose theta are not quantiles (seen: a_c 7e-4 binned, 1.4e-4 tensor).
  CHECK(s.a_c <= 3e-3);
  CHECK(s.a_c_tensor <= 3e-3);
  CHECK(s.a_n <= 1e-12);
  CHECK(s.a_t <= 1e-12);
}

TEST_CASE("fabric 2d is centrosymmetric: (n, ft) and (-n, -ft) give the same bits",
          "[unit][fabric]") {
  const std::vector<FabricContact> set =
      synthetic_2d({0.3, 0.5, 0.2, 2.0, 0.15, 1.0}, 5000, 7.0, 0.4);
  std::vector<FabricContact> every_other = set, all = set;
  for (std::size_t i = 0; i < set.size(); ++i) {
    all[i].normal = -set[i].normal;
    all[i].ft = -set[i].ft;
    if (i % 2 == 1) every_other[i] = all[i];
  }
  // And contacts exactly on the bin boundaries and on the x axis (theta = 0 and pi, n_z = -0).
  for (const double deg : {0.0, 10.0, 90.0, 170.0, 180.0}) {
    const Vec3 n(std::cos(deg * kDeg), 0.0, std::sin(deg * kDeg));
    every_other.push_back({n, 1.0, Vec3(0.1, 0.0, 0.2)});
    all.push_back({-n, 1.0, Vec3(-0.1, 0.0, -0.2)});
  }
  every_other.push_back({Vec3(1.0, 0.0, -0.0), 2.0, Vec3(0.0, 0.0, 1.0)});
  all.push_back({Vec3(-1.0, 0.0, 0.0), 2.0, Vec3(-0.0, 0.0, -1.0)});
  check_same(fabric_2d(every_other), fabric_2d(all));
}

TEST_CASE("fabric 2d does not depend on the order of the contacts, up to rounding",
          "[unit][fabric]") {
  const std::vector<FabricContact> set =
      synthetic_2d({0.3522, 2.7981, 0.486, 2.9461, 0.2047, 1.3513}, 20000, 100.0);
  std::vector<FabricContact> shuffled = set;
  std::mt19937 rng(12345);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const Fabric2D a = fabric_2d(set), b = fabric_2d(shuffled);
  check_same(a, fabric_2d(set));  // the same order gives the same bits
  CHECK(a.bins.count == b.bins.count);
  for (int k = 0; k < 36; ++k) {
    CHECK(b.bins.fn[k] == Approx(a.bins.fn[k]).epsilon(1e-12));
    CHECK(b.bins.ft[k] == Approx(a.bins.ft[k]).epsilon(1e-12).margin(1e-12));
  }
  CHECK(b.f0 == Approx(a.f0).epsilon(1e-12));
  for (const auto& [u, v] : {std::pair{a.a_c, b.a_c},
                             {a.theta_c, b.theta_c},
                             {a.a_n, b.a_n},
                             {a.theta_n, b.theta_n},
                             {a.a_t, b.a_t},
                             {a.theta_t, b.theta_t},
                             {a.a_c_tensor, b.a_c_tensor},
                             {a.theta_c_tensor, b.theta_c_tensor}})
    CHECK(std::abs(u - v) <= 1e-12);
}

TEST_CASE("fabric 2d: a rotation about y by alpha turns every direction by -alpha (mod pi)",
          "[unit][fabric]") {
  // theta = atan2(n_z, n_x). The right-handed rotation about +y takes z towards x:
  // (cos th, 0, sin th) -> (cos(th - alpha), 0, sin(th - alpha)), so theta_c -> theta_c - alpha.
  // Forces turn with the normals (f_t . t_p is unchanged). Tensor: to rounding; bin sums: the
  // binning of the turned set differs: the count errors of two sets, 2 x 2.5e-4 (a), / 2a (theta).
  const Params p{0.3, 0.4, 0.35, 1.3, 0.2, 2.5};
  const std::vector<FabricContact> set = synthetic_2d(p, 72000, 50.0);
  const Fabric2D r0 = fabric_2d(set);
  for (const double alpha : {0.37, 30.0 * kDeg, -1.1, 2.9}) {
    CAPTURE(alpha);
    const Eigen::AngleAxisd rot(alpha, Vec3::UnitY());
    std::vector<FabricContact> turned = set;
    for (FabricContact& c : turned) {
      c.normal = rot * c.normal;
      c.ft = rot * c.ft;
    }
    const Fabric2D r = fabric_2d(turned);
    CHECK(std::abs(r.a_c_tensor - r0.a_c_tensor) <= 1e-12);
    CHECK(std::abs(angle_diff(r.theta_c_tensor, r0.theta_c_tensor - alpha)) <= 1e-12);
    CHECK(std::abs(r.f0 - r0.f0) <= 1e-12 * r0.f0);
    check_coefficient(r.a_c, r.theta_c, r0.a_c, r0.theta_c - alpha, 5e-4);
    check_coefficient(r.a_n, r.theta_n, r0.a_n, r0.theta_n - alpha, 5e-4);
    check_coefficient(r.a_t, r.theta_t, r0.a_t, r0.theta_t - alpha, 5e-4);
  }
}

TEST_CASE("fabric 2d section mode and contacts without a projection", "[unit][fabric]") {
  const std::vector<FabricContact> set = synthetic_2d({0.3, 0.5, 0.2, 2.0, 0.15, 1.0}, 3000, 7.0);
  std::vector<FabricContact> more = set;
  // Far out of the plane (|n_y| = 0.9 > sin 30 deg), with forces that would change everything.
  for (int i = 0; i < 500; ++i) {
    const double th = 0.1 * i, rho = std::sqrt(1.0 - 0.81);
    more.push_back({Vec3(rho * std::cos(th), i % 2 ? 0.9 : -0.9, rho * std::sin(th)), 1e3,
                    Vec3(1e3, 0.0, -1e3)});
  }
  const Fabric2D base = fabric_2d(set), section = fabric_2d(more, 10.0, 30.0);
  CHECK(section.n == base.n);
  CHECK(section.n_skipped == 500);
  Fabric2D expect = base;
  expect.n_skipped = 500;
  check_same(section, expect);
  CHECK(fabric_2d(more).n == 3500);  // without the section mode they count
  // A normal along y, or not finite, has no direction in x-z: left out, always.
  std::vector<FabricContact> odd = set;
  odd.push_back({Vec3(0.0, 1.0, 0.0), 5.0, Vec3(1.0, 0.0, 0.0)});
  odd.push_back({Vec3(std::nan(""), 0.0, 1.0), 5.0, Vec3(1.0, 0.0, 0.0)});
  Fabric2D expect2 = base;
  expect2.n_skipped = 2;
  check_same(fabric_2d(odd), expect2);
}

TEST_CASE("fabric 2d: empty input, zero forces and bad arguments", "[unit][fabric]") {
  const Fabric2D e = fabric_2d({});
  CHECK(e.n == 0);
  REQUIRE(e.bins.centre.size() == 36);
  CHECK(e.bins.count == std::vector<std::int64_t>(36, 0));
  CHECK(e.bins.E == std::vector<double>(36, 0.0));
  CHECK(e.bins.fn == std::vector<double>(36, 0.0));
  for (const double v : {e.f0, e.f0_angular, e.a_c, e.theta_c, e.a_n, e.theta_n, e.a_t, e.theta_t,
                         e.lsq.a_c, e.lsq.theta_c, e.lsq.a_n, e.lsq.theta_n, e.lsq.a_t,
                         e.lsq.theta_t, e.a_c_tensor, e.theta_c_tensor, e.phi(0, 0)})
    CHECK(std::isnan(v));
  // Every contact left out is the same as none.
  const FabricContact along_y{Vec3::UnitY(), 1.0, Vec3::Zero()};
  const Fabric2D y = fabric_2d(std::span(&along_y, 1));
  CHECK(y.n == 0);
  CHECK(y.n_skipped == 1);
  CHECK(std::isnan(y.a_c));
  // No force: the fabric is defined, the force coefficients are not.
  std::vector<FabricContact> unloaded = synthetic_2d({0.3, 0.5, 0.0, 0.0, 0.0, 0.0}, 1000, 0.0);
  const Fabric2D u = fabric_2d(unloaded);
  CHECK(u.a_c == Approx(0.3).margin(0.01));
  CHECK(u.f0 == 0.0);
  CHECK(std::isnan(u.a_n));
  CHECK(std::isnan(u.a_t));
  CHECK(std::isnan(u.lsq.a_n));
  // bin_deg must divide 180 into 3 to 18000 bins; the section band must be in (0, 90].
  for (const double bad : {7.0, 0.0, -10.0, 90.0, 180.0, 360.0, 11.0, 0.001, std::nan(""),
                           std::numeric_limits<double>::infinity()}) {
    CAPTURE(bad);
    CHECK_THROWS_AS(fabric_2d(unloaded, bad), std::invalid_argument);
    CHECK_THROWS_AS(fabric_2d({}, bad), std::invalid_argument);
  }
  for (const double good : {5.0, 7.5, 10.0, 15.0, 30.0, 60.0, 0.5})
    CHECK(fabric_2d(unloaded, good).bins.centre.size() ==
          static_cast<std::size_t>(std::lround(360.0 / good)));
  for (const double bad : {0.0, -5.0, 90.5, std::nan("")})
    CHECK_THROWS_AS(fabric_2d(unloaded, 10.0, bad), std::invalid_argument);
  CHECK(fabric_2d(unloaded, 10.0, 90.0).n == 1000);
}

namespace {

// 3D set with E(n) = (1/4pi)(1 + a:nn), a = alpha R diag(-1/2, -1/2, 1) R^T: rings at the
// quantiles z_j = G^-1((j + 1/2)/J) of the density p(z) = (1/2)[1 + alpha (3z^2 - 1)/2],
// G(z) = (1/2)[(z + 1) + (alpha/2)(z^3 - z)], K uniform azimuths each, turned by R. Forces:
// fn = f0 (1 + An:nn) and ft = (2/3) f0 [At n - (n.At n) n] (tangential): for this E, MODELS.md
// f.2 gives back a^n = An and a^t = At (chi = f0 (I/3 + 2 An / 15), zeta = f0 (2/15) At).
struct Set3D {
  std::vector<FabricContact> contacts;
  Mat3 a;
};

Set3D synthetic_3d(double alpha, const Mat3& R, const Mat3& An, const Mat3& At, double f0, int J,
                   int K) {
  Set3D s;
  Mat3 d = Mat3::Zero();
  d.diagonal() << -0.5, -0.5, 1.0;
  s.a = alpha * R * d * R.transpose();
  for (int j = 0; j < J; ++j) {
    const double u = (j + 0.5) / J;
    double lo = -1.0, hi = 1.0;
    for (int it = 0; it < 200; ++it) {
      const double z = 0.5 * (lo + hi);
      if (z <= lo || z >= hi) break;
      const double g = 0.5 * ((z + 1.0) + 0.5 * alpha * (z * z * z - z));
      (g < u ? lo : hi) = z;
    }
    const double z = 0.5 * (lo + hi), rho = std::sqrt(1.0 - z * z);
    for (int k = 0; k < K; ++k) {
      const double psi = 2.0 * kPi * (k + 0.5) / K + 0.618 * j;
      const Vec3 n = R * Vec3(rho * std::cos(psi), rho * std::sin(psi), z);
      const Vec3 ft = (2.0 / 3.0) * f0 * (At * n - n.dot(At * n) * n);
      s.contacts.push_back({n, f0 * (1.0 + n.dot(An * n)), ft});
    }
  }
  return s;
}

Mat3 axisymmetric(double magnitude, const Vec3& axis) {
  const Vec3 e = axis.normalized();
  return magnitude * (1.5 * e * e.transpose() - 0.5 * Mat3::Identity());
}

double max_abs(const Mat3& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("fabric 3d: one contact worked by hand", "[unit][fabric]") {
  // n = z, fn = 2, ft = 3 x: phi = zz, a = (15/2)(zz - I/3) = diag(-2.5, -2.5, 5), 1 + a:nn = 6,
  // chi = (2/6) zz, f0 = 1/3, a^n = diag(-2.5, -2.5, 5); zeta_ij = ft_i n_j / 6: only
  // zeta_xz = 0.5; a^t = (15/2) sym(zeta) / f0: xz = zx = 7.5 * 0.25 * 3 = 5.625.
  const FabricContact c{Vec3::UnitZ(), 2.0, Vec3(3.0, 0.0, 0.0)};
  const Fabric3D r = fabric_3d(std::span(&c, 1));
  Mat3 zz = Mat3::Zero();
  zz(2, 2) = 1.0;
  const Mat3 a_expect = Vec3(-2.5, -2.5, 5.0).asDiagonal();
  CHECK(r.n == 1);
  CHECK(max_abs(r.phi - zz) == 0.0);
  CHECK(max_abs(r.a - a_expect) <= 1e-14);
  CHECK(r.min_density_factor == Approx(6.0));
  CHECK(max_abs(r.chi - zz / 3.0) <= 1e-15);
  CHECK(r.f0 == Approx(1.0 / 3.0));
  CHECK(r.fn_mean == 2.0);
  CHECK(max_abs(r.a_n - a_expect) <= 1e-13);
  Mat3 zeta = Mat3::Zero();
  zeta(0, 2) = 0.5;
  CHECK(max_abs(r.zeta - zeta) <= 1e-15);
  Mat3 at = Mat3::Zero();
  at(0, 2) = at(2, 0) = 5.625;
  CHECK(max_abs(r.a_t - at) <= 1e-13);
  CHECK(r.a_principal.invariant == Approx(std::sqrt(1.5 * (2.5 * 2.5 * 2 + 25.0))));
  CHECK(r.a_principal.eigenvalues.x() == Approx(5.0));
  CHECK((r.a_principal.major - Vec3::UnitZ()).norm() <= 1e-12);
  CHECK(r.a_t_principal.eigenvalues.x() == Approx(5.625));
  CHECK((r.a_t_principal.major - Vec3(1.0, 0.0, 1.0).normalized()).norm() <= 1e-12);
  // One contact along n: the major axis of a is n, signed so its largest component is positive.
  for (const Vec3& v : {Vec3(-0.48, 0.6, -0.64), Vec3(-0.8, 0.36, 0.48), Vec3(0.0, -0.6, -0.8),
                        Vec3(0.28, -0.96, 0.0), Vec3(-1.0, 0.0, 0.0), Vec3(0.6, 0.0, -0.8)}) {
    const FabricContact one{v, 1.0, Vec3::Zero()};
    const Fabric3D q = fabric_3d(std::span(&one, 1));
    int big = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(v[i]) > std::abs(v[big])) big = i;
    const Vec3 expect = v[big] > 0.0 ? v : Vec3(-v);
    CAPTURE(v, q.a_principal.major);
    CHECK((q.a_principal.major - expect).norm() <= 1e-12);
  }
}

TEST_CASE("fabric 3d recovers known fabric and force tensors on a sphere grid", "[unit][fabric]") {
  // J = 600 rings of K = 24 azimuths. The azimuthal sums are exact (harmonics < 24); the ring
  // sums are a midpoint rule in the quantile variable, error ~ (1/24 J^2) [g'(1) - g'(0)] ~ 1e-6
  // for the degree-4 integrands here, times 15/2 (seen: 3.3e-6 in a, falling as 1/J^2).
  // Tolerance 2e-5 on every entry.
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  const Mat3 An = axisymmetric(0.5, Vec3(0.3, -0.2, 1.0));
  const Mat3 R3 = Eigen::AngleAxisd(-1.2, Vec3(0.5, 1.0, -0.4).normalized()).toRotationMatrix();
  const Mat3 At = R3 * Vec3(0.3, -0.1, -0.2).asDiagonal() * R3.transpose();
  const double alpha = 0.6, f0 = 40.0;
  const Set3D s = synthetic_3d(alpha, R, An, At, f0, 600, 24);
  const Fabric3D r = fabric_3d(s.contacts);
  CAPTURE(r.a, r.a_n, r.a_t);
  CHECK(r.n == 600 * 24);
  CHECK(max_abs(r.a - s.a) <= 2e-5);
  CHECK(std::abs(r.a.trace()) <= 1e-13);
  CHECK(max_abs(r.a - r.a.transpose()) == 0.0);
  CHECK(r.f0 == Approx(f0).epsilon(2e-5));
  CHECK(max_abs(r.a_n - An) <= 2e-5);
  CHECK(max_abs(r.a_t - At) <= 2e-5);
  CHECK(std::abs(r.zeta.trace()) <= 1e-12 * f0);  // purely tangential ft
  CHECK(std::abs(r.a_t.trace()) <= 1e-12);
  CHECK(std::abs(r.a_n.trace()) <= 1e-13);
  // The plain mean of fn is the E-weighted mean f0 (1 + (2/15) a:An), not tr chi.
  CHECK(r.fn_mean ==
        Approx(f0 * (1.0 + (2.0 / 15.0) * (s.a.cwiseProduct(An)).sum())).epsilon(2e-5));
  // Invariants sqrt(3/2 t:t): axisymmetric m (3/2 ee - I/2) has 3/2 |m|.
  CHECK(r.a_principal.invariant == Approx(1.5 * alpha).epsilon(2e-5));
  CHECK(r.a_n_principal.invariant == Approx(0.75).epsilon(2e-5));
  CHECK(r.a_t_principal.invariant == Approx(std::sqrt(1.5 * (0.09 + 0.01 + 0.04))).epsilon(2e-5));
  CHECK(r.a_principal.eigenvalues.x() == Approx(alpha).epsilon(2e-5));
  CHECK(std::abs(r.a_principal.major.dot(R.col(2))) >= 1.0 - 1e-8);
  CHECK(std::abs(r.a_n_principal.major.dot(Vec3(0.3, -0.2, 1.0).normalized())) >= 1.0 - 1e-8);
  CHECK(std::abs(r.a_t_principal.major.dot(R3.col(0))) >= 1.0 - 1e-8);
  // Unit, signed so that the largest-magnitude component is positive.
  for (const TensorPrincipal* t : {&r.a_principal, &r.a_n_principal, &r.a_t_principal}) {
    CHECK(t->major.norm() == Approx(1.0).epsilon(1e-14));
    CHECK(t->major.maxCoeff() == Approx(t->major.cwiseAbs().maxCoeff()).epsilon(1e-14));
    CHECK(t->eigenvalues.x() >= t->eigenvalues.y());
    CHECK(t->eigenvalues.y() >= t->eigenvalues.z());
  }
  // min over contacts of 1 + a:nn: the equator of the axis, 1 - alpha/2.
  CHECK(r.min_density_factor == Approx(1.0 - 0.5 * alpha).epsilon(1e-4));
}

TEST_CASE("fabric 3d: isotropy, centrosymmetry, empty input", "[unit][fabric]") {
  const Set3D iso = synthetic_3d(0.0, Mat3::Identity(), Mat3::Zero(), Mat3::Zero(), 5.0, 400, 24);
  const Fabric3D r = fabric_3d(iso.contacts);
  CHECK(max_abs(r.a) <= 2e-5);  // midpoint rule in z: a_zz = -2.5 / J^2
  CHECK(max_abs(r.a_n) <= 2e-5);
  CHECK(max_abs(r.a_t) == 0.0);
  CHECK(r.f0 == Approx(5.0).epsilon(1e-9));
  CHECK(r.a_principal.invariant <= 3e-5);
  // (n, ft) -> (-n, -ft) for every other contact: the same bits.
  const Mat3 R = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
  const Set3D s = synthetic_3d(0.4, R, axisymmetric(0.3, Vec3::UnitY()),
                               axisymmetric(0.2, Vec3::UnitX()), 2.0, 50, 12);
  std::vector<FabricContact> flipped = s.contacts;
  for (std::size_t i = 0; i < flipped.size(); i += 2) {
    flipped[i].normal = -flipped[i].normal;
    flipped[i].ft = -flipped[i].ft;
  }
  const Fabric3D x = fabric_3d(s.contacts), y = fabric_3d(flipped);
  for (const auto& [u, v] : {std::pair{&x.phi, &y.phi},
                             {&x.a, &y.a},
                             {&x.chi, &y.chi},
                             {&x.a_n, &y.a_n},
                             {&x.zeta, &y.zeta},
                             {&x.a_t, &y.a_t}})
    CHECK(*u == *v);
  CHECK(x.f0 == y.f0);
  CHECK(x.a_principal.major == y.a_principal.major);
  // Empty: N = 0, NaN everywhere.
  const Fabric3D e = fabric_3d({});
  CHECK(e.n == 0);
  for (const double v :
       {e.f0, e.fn_mean, e.phi(0, 0), e.a(1, 1), e.chi(2, 2), e.a_n(0, 1), e.zeta(1, 0),
        e.a_t(2, 1), e.a_principal.invariant, e.a_t_principal.major.x(), e.min_density_factor})
    CHECK(std::isnan(v));
}
