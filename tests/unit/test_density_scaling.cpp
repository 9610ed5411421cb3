// Density scaling changed by a stage (core::match_inertia_to_materials, a stage's
// `materials.NAME.mass_scale`): bodies take the new mass and inertia, keep their motion, and
// gravity still pulls on the true mass.
#include <catch2/catch.hpp>

#include "core/density_scaling.hpp"
#include "core/integrator.hpp"
#include "support/scenario.hpp"

using dem::core::ClumpTemplate;
using dem::core::Quat;
using dem::core::Vec3;
using dem::testing::Scenario;
using dem::testing::test_material;

namespace {

// Two touching pebbles on the x axis: an elongated clump with unequal principal moments.
ClumpTemplate dumbbell() {
  return dem::testing::rod_template("dumbbell", {-0.01, 0.01}, 0.01, Vec3(1.0e-9, 2.0e-9, 2.0e-9));
}

}  // namespace

TEST_CASE("a new mass_scale rescales mass and inertia and keeps velocity and spin",
          "[unit][density_scaling]") {
  Scenario s(test_material(1e7, 1.5, 0.3));
  const std::size_t a = s.add_sphere(Vec3(0, 0, 0), 0.01, Vec3(0.1, -0.2, 0.3));
  const int t = s.add_template(dumbbell());
  const Quat q(Eigen::AngleAxisd(0.6, Vec3(1, 2, 3).normalized()));
  const std::size_t b = s.add_clump(t, Vec3(0.1, 0, 0), 1.0, q, Vec3(-0.3, 0, 0), Vec3(1, -2, 3));
  auto& bd = s.state.bodies;
  const double ma = bd.mass[a], mb = bd.mass[b];
  const Vec3 ia = bd.inertia[a], ib = bd.inertia[b], lb = bd.angmom[b];
  const Vec3 va = bd.v[a], vb = bd.v[b], wb = bd.w[b];

  // Unchanged materials: nothing moves, bit for bit.
  CHECK(dem::core::match_inertia_to_materials(bd, s.state.templates, s.state.materials) == 0);
  CHECK(bd.mass[a] == ma);
  CHECK(bd.angmom[b] == lb);

  s.state.materials[0].mass_scale = 50.0;
  CHECK(dem::core::match_inertia_to_materials(bd, s.state.templates, s.state.materials) == 2);
  CHECK(bd.mass[a] == Approx(50.0 * ma).epsilon(1e-14));
  CHECK(bd.mass[b] == Approx(50.0 * mb).epsilon(1e-14));
  for (int k = 0; k < 3; ++k) {
    CHECK(bd.inertia[a][k] == Approx(50.0 * ia[k]).epsilon(1e-14));
    CHECK(bd.inertia[b][k] == Approx(50.0 * ib[k]).epsilon(1e-14));
    // The motion is kept: the clump's angular momentum follows its inertia, its spin does not.
    CHECK(bd.angmom[b][k] == Approx(50.0 * lb[k]).epsilon(1e-12));
  }
  CHECK(bd.v[a] == va);
  CHECK(bd.v[b] == vb);
  CHECK(bd.w[b] == wb);
  // A second call finds the masses in agreement.
  CHECK(dem::core::match_inertia_to_materials(bd, s.state.templates, s.state.materials) == 0);

  // Back to the config's scale: the original mass again.
  s.state.materials[0].mass_scale = 1.0;
  CHECK(dem::core::match_inertia_to_materials(bd, s.state.templates, s.state.materials) == 2);
  CHECK(bd.mass[b] == Approx(mb).epsilon(1e-14));
}

TEST_CASE("after a change of mass_scale gravity pulls on the true mass: free fall at g / scale",
          "[unit][density_scaling]") {
  for (const double scale : {1.0, 50.0}) {
    Scenario s(test_material(1e7, 1.5, 0.3));
    s.state.gravity = Vec3(0, 0, -9.81);
    const auto gid = s.state.bodies.gid[s.add_sphere(Vec3(0, 0, 1.0), 0.01)];
    s.state.materials[0].mass_scale = scale;
    dem::core::match_inertia_to_materials(s.state.bodies, s.state.templates, s.state.materials);
    s.start();
    const double dt = s.state.dt;
    s.step(100);
    // The weight m g moves the inertial mass scale m: dv = g dt / scale per step (no contacts,
    // no local damping in the test material).
    const double dv = -s.state.bodies.v[s.index_of(gid)].z();
    CHECK(dv == Approx(100.0 * 9.81 * dt / scale).epsilon(1e-9));
  }
}
