// Momentum conservation of a free cloud of frictional, damped spheres under the leapfrog scheme
// (MODELS.md c.3, a.3, a.4): pair forces are equal and opposite and act at one shared contact
// point, so the sums below change only by round-off.
//
// Which combination is exact. The store holds x^n and v^{n-1/2}, w^{n-1/2} between steps. A step
// does v^{n+1/2} = v^{n-1/2} + dt_v F^n / m, w^{n+1/2} = w^{n-1/2} + dt_v M^n / I,
// x^{n+1} = x^n + dt v^{n+1/2}. Then
//   P = sum m v                          changes by dt_v sum F^n = 0;
//   L_n = sum x^n x m v^{n-1/2} + I w^{n-1/2}:
//   L_{n+1} = sum (x^n + dt v^{n+1/2}) x m v^{n+1/2} + I w^{n+1/2}
//           = sum x^n x m v^{n+1/2} + I w^{n+1/2}          (v x v = 0)
//           = L_n + dt_v sum (x^n x F^n + M^n) = L_n,
// because each pair adds x_j x F + (x_c - x_j) x F - x_i x F - (x_c - x_i) x F = 0. So L is
// exact when formed from the stored positions and velocities as they are (no reconstruction of
// x^n from x^{n+1} is needed: x^{n+1} x v^{n+1/2} = x^n x v^{n+1/2}), for any sequence of steps
// (the automatic time step varies at rebuilds here).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/counter_rng.hpp"
#include "core/linear_contact.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

namespace {

struct Totals {
  Vec3 momentum = Vec3::Zero();
  Vec3 angular = Vec3::Zero();
  Vec3 spin = Vec3::Zero();     // the part sum I w
  double momentum_scale = 0.0;  // sum m |v|
  double angular_scale = 0.0;   // sum m |x| |v| + I |w|
  double spin_scale = 0.0;      // sum I |w|
};

// Long-double sums, so that the measurement adds no round-off of its own worth mentioning.
Totals totals(const dem::core::State& s) {
  const auto& bd = s.bodies;
  long double p[3] = {0, 0, 0}, l[3] = {0, 0, 0}, sp[3] = {0, 0, 0};
  long double ps = 0, ls = 0, ss = 0;
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const Vec3 mv = bd.mass[b] * bd.v[b];
    const Vec3 orbital = bd.x[b].cross(mv);
    const Vec3 spin = bd.inertia[b][0] * bd.w[b];
    for (int c = 0; c < 3; ++c) {
      p[c] += mv[c];
      l[c] += static_cast<long double>(orbital[c]) + spin[c];
      sp[c] += spin[c];
    }
    ps += mv.norm();
    ls += bd.x[b].norm() * mv.norm() + spin.norm();
    ss += spin.norm();
  }
  Totals t;
  for (int c = 0; c < 3; ++c) {
    t.momentum[c] = static_cast<double>(p[c]);
    t.angular[c] = static_cast<double>(l[c]);
    t.spin[c] = static_cast<double>(sp[c]);
  }
  t.momentum_scale = static_cast<double>(ps);
  t.angular_scale = static_cast<double>(ls);
  t.spin_scale = static_cast<double>(ss);
  return t;
}

// 7^3 spheres of radius 0.6..1 r0 on a jittered lattice of spacing 2.05 r0, with random
// velocities (+-0.3 m/s), a mild implosion towards the centre, a drift and random spins.
void fill_cloud(Scenario& s, double r0, std::uint64_t seed) {
  const int per_side = 7;
  const double spacing = 2.05 * r0;
  const Vec3 centre = Vec3::Constant(0.5 * (per_side - 1) * spacing);
  const Vec3 drift(0.2, -0.1, 0.05);
  int id = 0;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k, ++id) {
        auto u = [&](int c) { return 2.0 * dem::core::counter_uniform(seed, 7, id, c) - 1.0; };
        const double r = r0 * (0.8 + 0.2 * u(0));
        const Vec3 x = Vec3(i, j, k) * spacing + 0.02 * r0 * Vec3(u(1), u(2), u(3));
        const Vec3 v = 0.3 * Vec3(u(4), u(5), u(6)) - 10.0 * (x - centre) + drift;
        const std::size_t b = s.add_sphere(x, r, v);
        s.state.bodies.w[b] = 0.3 / r0 * Vec3(u(7), u(8), u(9));
      }
}

}  // namespace

TEST_CASE("a free cloud of frictional damped spheres conserves linear and angular momentum",
          "[unit][conservation]") {
  Scenario s(dem::testing::damped_test_material());
  const double r0 = 0.005;
  fill_cloud(s, r0, 2024);
  s.state.skin = 0.2 * r0;
  s.start();  // automatic time step, renewed at every rebuild
  const Totals t0 = totals(s.state);
  REQUIRE(t0.momentum.norm() > 0.01 * t0.momentum_scale);  // a non-trivial total
  REQUIRE(t0.angular.norm() > 0.0);

  // Tolerance. Forces are exactly antisymmetric (one slot, negated) and share the contact point,
  // so only rounding remains: each step, each body's v, w and x update rounds at most by
  // eps/2 = 1.1e-16 relative to its own terms, i.e. by about eps * (scale) per step in total
  // (far less on average: the rounding errors of different bodies and steps cancel like a random
  // walk). 1e-12 per 1e4 steps is this worst case, n eps = 1.1e-12; a real asymmetry, e.g. a
  // pair force or contact point differing in the last digits between its two sides, breaks it.
  const int n_steps = 20000;
  long contact_steps = 0, slipping_steps = 0;
  double worst_p = 0.0, worst_l = 0.0;
  for (int n = 1; n <= n_steps; ++n) {
    s.step();
    for (const unsigned char flags : s.state.pairs.touching) {
      if (flags & dem::core::ContactHistory::kTouching) ++contact_steps;
      if (flags & dem::core::ContactHistory::kSlipping) ++slipping_steps;
    }
    const Totals t = totals(s.state);
    const double allowed = 1e-12 * std::max(1.0, n / 1e4);
    worst_p = std::max(worst_p, (t.momentum - t0.momentum).norm() / t0.momentum_scale / allowed);
    worst_l = std::max(worst_l, (t.angular - t0.angular).norm() / t0.angular_scale / allowed);
  }
  const Totals t1 = totals(s.state);
  INFO("contact steps " << contact_steps << ", slipping " << slipping_steps << ", rebuilds "
                        << s.state.rebuilds << ", dt " << s.state.dt);
  INFO("drift / allowed: momentum " << worst_p << ", angular momentum " << worst_l);
  INFO("sum I w changed by " << (t1.spin - t0.spin).norm() / t0.spin_scale << " of sum I |w|");
  // The test means something only with many collisions (a contact lasts ~20 steps here, so 5e4
  // contact steps are ~2500 collisions) and friction exchanging orbital and spin angular momentum
  // (by orders of magnitude more than the tolerance).
  CHECK(contact_steps > 50000);
  CHECK(slipping_steps > 5000);
  CHECK((t1.spin - t0.spin).norm() > 0.01 * t0.spin_scale);
  CHECK(worst_p <= 1.0);
  CHECK(worst_l <= 1.0);
}
