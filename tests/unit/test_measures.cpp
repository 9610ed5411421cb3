// Global measures (core::measure): the rms speed that a stage's stop_speed compares with.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/measures.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

TEST_CASE("rms speed is the mass-weighted rms of the free bodies' velocities", "[unit][measures]") {
  Scenario s(dem::testing::test_material(318e6, 1.5, 0.3));
  s.add_sphere(Vec3(0, 0, 0), 0.01, Vec3(0.3, 0, 0));
  s.add_sphere(Vec3(1, 0, 0), 0.02, Vec3(0, -0.1, 0.2));
  const std::size_t fixed = s.add_sphere(Vec3(2, 0, 0), 0.02, Vec3(5, 0, 0));
  s.state.bodies.dof[fixed] = dem::core::kFixAll;  // a clamp moving at 5 m/s does not count
  s.start();
  const auto& bd = s.state.bodies;
  const double m1 = bd.mass[0], m2 = bd.mass[1];
  const double expected = std::sqrt((m1 * 0.09 + m2 * 0.05) / (m1 + m2));
  const dem::core::Measures m = dem::core::measure(s.state, s.collectives);
  CHECK(m.rms_speed == Approx(expected).epsilon(1e-14));
  CHECK(m.max_speed == Approx(5.0).epsilon(1e-14));  // max_speed counts every body
}
