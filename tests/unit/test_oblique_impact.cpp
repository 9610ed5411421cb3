// Oblique impact of a sphere on a plane wall with Coulomb friction: the rigid-body limits of the
// linear contact (MODELS.md h.4, a.3). No gravity, no damping, zero initial spin.
// Geometry: wall z = 0 with normal +z, the sphere moves along +x and down; the contact point is
// below the centre, so friction along -x spins it about +y: u = v_x - w_y r is the slip velocity
// of the contact point and a tangential impulse J (on the sphere, along x) changes
//   v_x by J / m,  w_y by -r J / I = -5 J / (2 m r),  u by J (1/m + r^2/I) = 7 J / (2 m).
// (a) Gross sliding (u > 7 mu v_n throughout): J = -mu * (normal impulse) = -2 mu m v_n, so
//     v_x' = v_t - 2 mu v_n and w_y' = 5 mu v_n / r.
// (b) Sticking with kappa = kn/ks = 7/2: the tangential spring on the effective mass 2m/7 has the
//     frequency sqrt(7 ks / 2m) = sqrt(kn / m) of the normal one, so Fs / Fn = ks u / (kn v_n)
//     stays constant, the contact sticks when mu >= u / (kappa v_n), and after the half period u
//     is reversed: u' = -u. J = (2m/7)(u' - u) = -(4/7) m v_t gives v_x' = (3/7) v_t and
//     w_y' = (10/7) v_t / r.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/linear_contact.hpp"
#include "support/scenario.hpp"

using dem::core::ContactHistory;
using dem::core::Vec3;
using dem::testing::Scenario;

namespace {

constexpr double kRadius = 0.01;
constexpr double kEmod = 1e8;
constexpr double kDensity = 2650.0;

struct ContactStep {
  double fn;           // linear normal force
  double shear_ratio;  // |Fs| / Fn
  bool slipping;
};

struct ImpactOutcome {
  Vec3 v = Vec3::Zero();  // after the contact
  Vec3 w = Vec3::Zero();
  std::vector<ContactStep> steps;  // one per contact step
  double peak_fn() const {
    double p = 0.0;
    for (const ContactStep& c : steps) p = std::max(p, c.fn);
    return p;
  }
  int slipping_steps() const {
    return static_cast<int>(
        std::count_if(steps.begin(), steps.end(), [](const ContactStep& c) { return c.slipping; }));
  }
};

double sphere_mass() { return kDensity * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3); }

// The contact lasts pi sqrt(m / kn); the step is 1/1000 of it. The sphere starts just above the
// wall, placed so that its first overlap is almost a whole step's approach (the shear and normal
// springs then start together, as in the continuous model).
ImpactOutcome impact(double v_n, double v_t, double kratio, double mu) {
  Scenario s(dem::testing::test_material(kEmod, kratio, mu, kDensity));
  const double m = sphere_mass();
  const double kn = dem::core::linear_kn_wall(kEmod, kRadius);
  const double dt = std::numbers::pi * std::sqrt(m / kn) / 1000.0;
  s.add_sphere(Vec3(0, 0, kRadius + 20.01 * v_n * dt), kRadius, Vec3(v_t, 0, -v_n));
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  s.set_dt(dt);
  s.start();
  ImpactOutcome out;
  bool was_touching = false;
  for (int k = 0; k < 100000; ++k) {
    s.step();
    const auto& wl = s.state.wall_contacts;
    bool touching = false;
    for (std::size_t e = 0; e < wl.size(); ++e) {
      for (int t = 0; t < wl.n_touch[e]; ++t) {
        const ContactHistory& h = wl.touch[e * dem::core::kMaxWallTouches + t].h;
        touching = true;
        out.steps.push_back({h.fn, h.fn > 0.0 ? h.fs.norm() / h.fn : 0.0,
                             (h.flags & ContactHistory::kSlipping) != 0});
      }
    }
    if (was_touching && !touching) break;
    was_touching = touching;
  }
  out.v = s.state.bodies.v[0];
  out.w = s.state.bodies.w[0];
  return out;
}

}  // namespace

TEST_CASE("oblique impact in gross sliding: tangential impulse is mu times the normal one",
          "[unit][friction]") {
  const double v_n = 0.2, v_t = 2.0, mu = 0.3;  // u = 2 > 7 mu v_n = 0.42: slides throughout
  const ImpactOutcome out = impact(v_n, v_t, 1.5, mu);
  const int n = static_cast<int>(out.steps.size());
  INFO("contact steps " << n << ", slipping " << out.slipping_steps());
  REQUIRE(n >= 500);
  CHECK(out.slipping_steps() == n);
  CHECK(out.v.z() == Approx(v_n).epsilon(1e-3));  // undamped: normal speed reversed
  CHECK(out.v.x() - v_t == Approx(-2.0 * mu * v_n).epsilon(0.01));
  CHECK(out.w.y() == Approx(5.0 * mu * v_n / kRadius).epsilon(0.01));
  CHECK(std::fabs(out.v.y()) < 1e-12 * v_t);
  CHECK(std::fabs(out.w.x()) + std::fabs(out.w.z()) < 1e-12 * v_t / kRadius);
}

// The lever arm of the shear force is r - overlap/2, not r, so the tangential frequency is lower
// than the normal one by a relative 5/14 overlap/r (~3e-4 here): at the very end, where Fn -> 0,
// the residual shear force exceeds mu Fn, and the continuous model slips there too. The oracle is
// therefore "no slip while Fn is above 1% of its peak" (in practice only the last step slips).
TEST_CASE("oblique impact with kappa = 7/2 sticks and reverses the contact-point velocity",
          "[unit][friction]") {
  const double v_n = 0.2, v_t = 0.1, kratio = 3.5;
  const double mu_stick = v_t / (kratio * v_n);  // = ks u / (kn v_n) = 1/7
  SECTION("mu above the threshold: no slip, u' = -u") {
    const ImpactOutcome out = impact(v_n, v_t, kratio, 2.0 * mu_stick);
    const double peak = out.peak_fn();
    int slipping_under_load = 0;
    double ratio_lo = 1e300, ratio_hi = 0.0;
    for (const ContactStep& c : out.steps) {
      if (c.slipping && c.fn > 0.01 * peak) ++slipping_under_load;
      if (c.fn > 0.1 * peak) {
        ratio_lo = std::min(ratio_lo, c.shear_ratio);
        ratio_hi = std::max(ratio_hi, c.shear_ratio);
      }
    }
    INFO("contact steps " << out.steps.size() << ", slipping " << out.slipping_steps()
                          << ", |Fs|/Fn in [" << ratio_lo << ", " << ratio_hi << "]");
    REQUIRE(out.steps.size() >= 500);
    CHECK(slipping_under_load == 0);
    CHECK(out.slipping_steps() <= 1);
    CHECK(ratio_lo == Approx(mu_stick).epsilon(0.02));  // Fs / Fn constant: the closed form
    CHECK(ratio_hi == Approx(mu_stick).epsilon(0.02));
    CHECK(out.v.z() == Approx(v_n).epsilon(1e-3));
    CHECK(out.v.x() == Approx(3.0 / 7.0 * v_t).epsilon(0.01));
    CHECK(out.w.y() == Approx(10.0 / 7.0 * v_t / kRadius).epsilon(0.01));
    CHECK(out.v.x() - out.w.y() * kRadius == Approx(-v_t).epsilon(0.01));
  }
  SECTION("mu below the threshold: the contact slips") {
    const double mu = 0.8 * mu_stick;
    const ImpactOutcome out = impact(v_n, v_t, kratio, mu);
    CHECK(out.slipping_steps() > 0.1 * static_cast<double>(out.steps.size()));
    // Coulomb bounds the tangential impulse by mu times the normal one, 2 m v_n.
    CHECK(std::fabs(out.v.x() - v_t) <= 2.0 * mu * v_n * 1.001);
    CHECK(out.v.x() > 3.0 / 7.0 * v_t * 1.01);  // less tangential impulse than when sticking
  }
}
