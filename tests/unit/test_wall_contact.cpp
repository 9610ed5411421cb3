// A sphere on a plane wall: resting force, elastic rebound.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/linear_contact.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

TEST_CASE("sphere resting on a plane: contact force equals m g after settling", "[unit][wall]") {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.32);
  mat.local_damping = 0.7;
  Scenario s(mat);
  const double r = 0.0085;
  s.add_sphere(Vec3(0, 0, r + 1e-4), r);
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  s.state.gravity = Vec3(0, 0, -9.81);
  s.set_dt(5e-6);
  s.start();
  s.step(100000);
  const double mg = s.state.bodies.mass[0] * 9.81;
  CHECK(s.state.walls[0].force.z() == Approx(-mg).epsilon(1e-9));
  CHECK(std::fabs(s.state.walls[0].force.x()) < 1e-12 * mg);
}

TEST_CASE("undamped sphere bouncing on a plane keeps its rebound height", "[unit][wall]") {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.32);
  Scenario s(mat);
  const double r = 0.0085;
  s.add_sphere(Vec3(0, 0, r + 1e-4), r, Vec3(0, 0, -0.5));
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  s.set_dt(1e-6);
  s.start();
  s.step(20000);
  CHECK(s.state.bodies.v[0].z() == Approx(0.5).epsilon(1e-3));
}
