// Static relaxation (State::quench, a stage's `quench = true`): each step starts from rest, so it
// moves a body by F dt^2 / m and overlaps push apart without momentum; the move's velocity
// dt F / m is kept for the next step's incremental springs, and bring_to_rest ends the stage.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/integrator.hpp"
#include "core/linear_contact.hpp"
#include "support/scenario.hpp"

using dem::core::Quat;
using dem::core::Vec3;
using dem::testing::Scenario;
using dem::testing::test_material;

namespace {

// Two spheres of radius r overlapping by `overlap` along x (no contact damping, no gravity).
Scenario overlapping_pair(double r, double overlap, bool quench) {
  Scenario s(test_material(318e6, 1.5, 0.0));
  s.add_sphere(Vec3(-r + 0.5 * overlap, 0, 0), r);
  s.add_sphere(Vec3(r - 0.5 * overlap, 0, 0), r);
  s.state.quench = quench;
  s.start();
  return s;
}

double gap(const Scenario& s, double r) {
  return (s.state.bodies.x[1] - s.state.bodies.x[0]).norm() - 2 * r;
}

}  // namespace

TEST_CASE("a quenched step moves each body by F dt^2 / m at the velocity dt F / m", "[unit][quench]") {
  const double r = 0.01, overlap = 1e-4;
  Scenario s = overlapping_pair(r, overlap, true);
  const double kn = dem::core::linear_kn_pair(318e6, r, r), m = s.state.bodies.mass[0];
  const double dt = s.state.dt;
  s.step();
  // The first step's force is kn * overlap on each sphere, away from the other.
  CHECK(gap(s, r) == Approx(-overlap + 2.0 * kn * overlap * dt * dt / m).epsilon(1e-9));
  for (const Vec3& v : s.state.bodies.v) CHECK(v.norm() == Approx(kn * overlap * dt / m).epsilon(1e-9));
  // The second step starts from rest again: it moves by its own force only, not by two kicks.
  const double gap1 = gap(s, r);
  s.step();
  CHECK(gap(s, r) - gap1 == Approx(-2.0 * kn * gap1 * dt * dt / m).epsilon(1e-6));
  dem::core::bring_to_rest(s.state.bodies);
  for (const Vec3& v : s.state.bodies.v) CHECK(v.norm() == 0.0);
}

TEST_CASE("quenched overlaps relax to zero with no kinetic energy, unquenched ones fly apart",
          "[unit][quench]") {
  const double r = 0.01, overlap = 1e-4;
  Scenario q = overlapping_pair(r, overlap, true);
  Scenario free = overlapping_pair(r, overlap, false);
  q.step(2000);
  free.step(2000);
  // Steepest descent: the overlap decays geometrically and never turns into a gap.
  CHECK(gap(q, r) < 0.0);
  CHECK(gap(q, r) > -1e-9 * overlap);
  for (const Vec3& v : q.state.bodies.v) CHECK(v.norm() < 1e-9 * overlap / q.state.dt);
  // Without the quench the spring's energy becomes motion: they separate and keep moving.
  CHECK(gap(free, r) > 10.0 * overlap);
  CHECK(free.state.bodies.v[0].norm() > 0.0);
}

TEST_CASE("a quench zeroes only the free components: a prescribed velocity stays",
          "[unit][quench]") {
  const double r = 0.01, overlap = 1e-4;
  Scenario s = overlapping_pair(r, overlap, true);
  auto& bd = s.state.bodies;
  const std::size_t b = s.index_of(bd.gid[1]);
  bd.dof[b] = dem::core::kFixVx;
  bd.v[b] = Vec3(0.01, 0.02, 0.0);
  s.step(3);
  CHECK(bd.v[b].x() == 0.01);
  CHECK(bd.v[b].y() == 0.0);
}

TEST_CASE("a quenched clump pushed off-centre turns but keeps only one step's spin",
          "[unit][quench]") {
  // A dumbbell tilted about y with its lower pebble pressed into the floor: the contact force
  // has a lever, so the clump turns each step; the quench keeps L = dt M of the last step only,
  // and bring_to_rest leaves omega = L = 0.
  Scenario s(test_material(318e6, 1.5, 0.0));
  const double r = 0.01, a = 0.02;
  dem::core::ClumpTemplate t;
  t.name = "dumbbell";
  t.pebble_pos = {Vec3(-a, 0, 0), Vec3(a, 0, 0)};
  t.pebble_radius = {r, r};
  t.volume = 2 * 4.19e-6;
  t.inertia = Vec3(3e-11, 4e-9, 4e-9);
  t.bounding_radius = a + r;
  const int id = s.add_template(t);
  const Quat q0(Eigen::AngleAxisd(0.5, Vec3::UnitY()));
  s.add_clump(id, Vec3(0, 0, a * std::sin(0.5) + r - 1e-4), 1.0, q0);
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  s.state.quench = true;
  s.start();
  s.step(5);
  auto& bd = s.state.bodies;
  const double dt = s.state.dt;
  CHECK(bd.t[0].norm() > 0.0);
  CHECK((bd.angmom[0] - dt * bd.t[0]).norm() <= 1e-12 * bd.angmom[0].norm());
  CHECK((bd.v[0] - dt / bd.mass[0] * bd.f[0]).norm() <= 1e-12 * bd.v[0].norm());
  dem::core::bring_to_rest(bd);
  CHECK(bd.w[0].norm() == 0.0);
  CHECK(bd.angmom[0].norm() == 0.0);
  CHECK(bd.v[0].norm() == 0.0);
  CHECK(bd.q[0].angularDistance(q0) > 0.0);
  CHECK(bd.x[0].z() > a * std::sin(0.5) + r - 1e-4);  // pushed up, off the floor
}
