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

TEST_CASE("a body with prescribed velocity keeps it through a collision", "[unit][dof]") {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.32);
  Scenario s(mat);
  const double r = 0.0085;
  s.add_sphere(Vec3(0, 0, 0), r, Vec3(0.2, 0, 0));  // driven
  s.add_sphere(Vec3(2 * r + 2e-4, 0.3 * r, 0), r);  // struck off-centre
  s.state.bodies.dof[0] = dem::core::kFixAll;
  s.set_dt(2e-7);
  s.start();
  s.step(20000);
  const std::size_t driven = s.index_of(1), struck = s.index_of(2);
  CHECK(s.state.bodies.v[driven] == Vec3(0.2, 0, 0));  // exactly: no force is applied to it
  CHECK(s.state.bodies.w[driven] == Vec3::Zero());
  CHECK(s.state.bodies.x[driven].x() == Approx(0.2 * s.state.time).epsilon(1e-12));
  CHECK(s.state.bodies.v[struck].x() > 0.1);  // it was hit and pushed along
}

TEST_CASE("a moving plane wall pushes a sphere and reports the reaction", "[unit][wall]") {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.0);
  Scenario s(mat);
  const double r = 0.0085;
  s.add_sphere(Vec3(r + 1e-4, 0, 0), r);
  dem::core::Wall& w = s.add_plane(Vec3::Zero(), Vec3::UnitX());
  w.velocity = Vec3(0.05, 0, 0);
  s.set_dt(2e-7);
  s.start();
  double max_reaction = 0.0;
  for (int k = 0; k < 20000; ++k) {
    s.step();
    max_reaction = std::max(max_reaction, -s.state.walls[0].force.x());
  }
  // An elastic hit by a wall at speed u sends the sphere away at 2u.
  CHECK(s.state.bodies.v[0].x() == Approx(0.1).epsilon(1e-3));
  CHECK(s.state.walls[0].origin.x() == Approx(0.05 * s.state.time).epsilon(1e-9));
  CHECK(max_reaction > 0.0);
  CHECK(s.state.walls[0].force.norm() == 0.0);  // separated by now
}

TEST_CASE("density scaling: gravity pulls on the true mass, the inertia is scaled", "[unit][wall]") {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.32);
  mat.local_damping = 0.7;
  mat.mass_scale = 100.0;
  Scenario s(mat);
  const double r = 0.0085;
  s.add_sphere(Vec3(0, 0, r + 1e-4), r);
  s.add_sphere(Vec3(1.0, 0, 0.5), r);  // free, far from the wall
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  const double true_mass = s.state.bodies.mass[0];
  for (std::size_t b = 0; b < 2; ++b) {  // the case builder makes bodies of rho * mass_scale
    s.state.bodies.mass[b] *= 100.0;
    s.state.bodies.inertia[b] *= 100.0;
  }
  s.state.gravity = Vec3(0, 0, -9.81);
  s.state.local_damping_override = 0.0;  // damping would slow the free fall
  s.set_dt(5e-6);
  s.start();
  s.step(2000);
  // Free fall at g / mass_scale: a heavier inertia, the true weight.
  const std::size_t free_body = s.index_of(2);
  CHECK(s.state.bodies.v[free_body].z() == Approx(-9.81 / 100.0 * s.state.time).epsilon(1e-6));
  s.state.local_damping_override = 0.7;
  s.step(400000);
  CHECK(s.state.walls[0].force.z() == Approx(-true_mass * 9.81).epsilon(1e-9));
}

TEST_CASE("an inactive wall touches nothing", "[unit][wall]") {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.32);
  Scenario s(mat);
  const double r = 0.0085;
  s.add_sphere(Vec3(0, 0, r + 1e-4), r, Vec3(0, 0, -0.5));
  dem::core::Wall& w = s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  w.active = false;
  s.set_dt(1e-6);
  s.start();
  s.step(40000);  // 20 mm: through the plane's place
  CHECK(s.state.bodies.v[0].z() == Approx(-0.5).epsilon(1e-12));  // no gravity, nothing hit
  CHECK(s.state.bodies.x[0].z() < -r);                           // through the plane
  CHECK(s.state.walls[0].force.norm() == 0.0);
  CHECK(s.state.wall_contacts.size() == 0);
}
