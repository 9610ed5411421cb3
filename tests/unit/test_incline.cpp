// A sphere on an incline (gravity tilted, plane wall): rolls without slip with
// a = 5/7 g sin(theta) when tan(theta) < 7/2 mu, slides with a = g (sin(theta) - mu cos(theta))
// otherwise (MODELS.md h.4).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "support/scenario.hpp"

using dem::core::Vec3;

namespace {

// Returns the measured acceleration along the slope and the final slip speed v - omega r.
std::pair<double, double> roll(double theta_deg, double mu) {
  auto mat = dem::testing::test_material(318e6, 1.5, mu);
  mat.damp_normal = 0.3;  // settles the normal contact oscillation at the start
  dem::testing::Scenario s(mat);
  const double r = 0.0085, g = 9.81;
  const double theta = theta_deg * std::numbers::pi / 180.0;
  const double m = 2650.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double kn = dem::core::linear_kn_wall(318e6, r);
  const double rest = m * g * std::cos(theta) / kn;  // equilibrium overlap
  s.add_sphere(Vec3(0, 0, r - rest), r);
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  s.state.gravity = Vec3(g * std::sin(theta), 0, -g * std::cos(theta));  // slope along +x
  s.state.skin = 0.002;
  s.set_dt(2e-6);
  s.start();
  s.step(5000);  // 10 ms: transients of the shear spring die out
  const double x0 = s.state.bodies.x[0].x(), v0 = s.state.bodies.v[0].x(), t0 = s.state.time;
  s.step(100000);  // 0.2 s
  const double dt = s.state.time - t0;
  const double a = 2.0 * (s.state.bodies.x[0].x() - x0 - v0 * dt) / (dt * dt);
  const double slip = s.state.bodies.v[0].x() - s.state.bodies.w[0].y() * r;
  return {a, slip};
}

}  // namespace

TEST_CASE("sphere on an incline rolls without slip below tan(theta) = 7/2 mu", "[unit][friction]") {
  const double g = 9.81, mu = 0.32;
  for (double theta : {10.0, 30.0, 45.0}) {  // 7/2 mu = 1.12: tan(45) = 1 < 1.12
    const auto [a, slip] = roll(theta, mu);
    INFO("theta = " << theta);
    CHECK(a == Approx(5.0 / 7.0 * g * std::sin(theta * std::numbers::pi / 180.0)).epsilon(0.01));
    CHECK(std::fabs(slip) < 1e-3);
  }
}

TEST_CASE("sphere on a steep incline slides with a = g (sin - mu cos)", "[unit][friction]") {
  const double g = 9.81, mu = 0.32;
  for (double theta : {50.0, 60.0}) {
    const auto [a, slip] = roll(theta, mu);
    const double t = theta * std::numbers::pi / 180.0;
    INFO("theta = " << theta);
    CHECK(a == Approx(g * (std::sin(t) - mu * std::cos(t))).epsilon(0.01));
    CHECK(slip > 0.01);
  }
}
