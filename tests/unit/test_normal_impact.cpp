// Two-sphere normal impact against the closed forms of the linear spring (MODELS.md h.4):
// contact duration pi sqrt(m*/kn), peak overlap v sqrt(m*/kn), and the restitution coefficient
// of the linear spring-dashpot, e = exp(-beta pi / sqrt(1 - beta^2)).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "core/linear_contact.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

namespace {

struct ImpactResult {
  double duration = 0.0, peak_overlap = 0.0, rebound_speed = 0.0;
};

// Spheres approach head-on along x with relative speed 2 v.
ImpactResult collide(double beta, double v, double dt_fraction) {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.32);
  mat.damp_normal = beta;
  Scenario s(mat);
  const double r = 0.0085;
  s.add_sphere(Vec3(-r - 1e-4, 0, 0), r, Vec3(v, 0, 0));
  s.add_sphere(Vec3(r + 1e-4, 0, 0), r, Vec3(-v, 0, 0));
  const double m = s.state.bodies.mass[0];
  const double kn = dem::core::linear_kn_pair(318e6, r, r);
  const double t_c = std::numbers::pi * std::sqrt(0.5 * m / kn);
  s.set_dt(t_c * dt_fraction);
  s.start();
  ImpactResult out;
  bool in_contact = false;
  double t_start = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    s.step();
    const auto& bd = s.state.bodies;
    const double gap = (bd.x[1] - bd.x[0]).norm() - 2 * r;
    if (gap < 0.0 && !in_contact) {
      in_contact = true;
      // first step with overlap: interpolate the touching time from the gap closing speed
      t_start = s.state.time + gap / (2 * v);
    }
    if (in_contact) out.peak_overlap = std::max(out.peak_overlap, -gap);
    if (in_contact && gap >= 0.0) {
      const double vrel = (bd.v[s.index_of(2)] - bd.v[s.index_of(1)]).x();
      out.duration = s.state.time - gap / vrel - t_start;
      out.rebound_speed = vrel;
      break;
    }
  }
  return out;
}

}  // namespace

TEST_CASE("two-sphere normal impact: duration and peak overlap of the linear spring", "[unit][contact]") {
  const double r = 0.0085, v = 0.5;
  const double m = 1000.0 * 0 + 2650.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double kn = dem::core::linear_kn_pair(318e6, r, r);
  const double m_eff = 0.5 * m;
  const ImpactResult res = collide(0.0, v, 1.0 / 400.0);
  CHECK(res.duration == Approx(std::numbers::pi * std::sqrt(m_eff / kn)).epsilon(0.005));
  CHECK(res.peak_overlap == Approx(2 * v * std::sqrt(m_eff / kn)).epsilon(0.005));
  CHECK(res.rebound_speed == Approx(2 * v).epsilon(1e-3));
}

TEST_CASE("two-sphere impact: restitution from the normal damping ratio", "[unit][contact]") {
  for (double beta : {0.05, 0.2, 0.5}) {
    const ImpactResult res = collide(beta, 0.5, 1.0 / 2000.0);
    const double e = std::exp(-beta * std::numbers::pi / std::sqrt(1.0 - beta * beta));
    INFO("beta = " << beta);
    CHECK(res.rebound_speed / 1.0 == Approx(e).epsilon(0.01));
  }
}
