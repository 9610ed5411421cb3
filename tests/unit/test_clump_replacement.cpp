// Spheres replaced by clumps (core/clump_replacement): solid volume conserved, the same clump for
// a gid whatever the order or the split of the bodies (rank independence), uniform orientations.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "core/clump_replacement.hpp"
#include "core/counter_rng.hpp"
#include "support/scenario.hpp"

namespace {

using dem::core::ClumpMatch;
using dem::core::Vec3;
using dem::testing::Scenario;
using dem::testing::test_material;

// Three overlapping pebbles; volume and inertia as a template builder would give (any positive
// values do for these checks).
dem::core::ClumpTemplate three_pebbles() {
  dem::core::ClumpTemplate t;
  t.name = "three";
  t.pebble_pos = {Vec3(-0.6, 0, 0), Vec3(0, 0.1, 0), Vec3(0.6, 0, 0)};
  t.pebble_radius = {0.5, 0.7, 0.4};
  t.volume = 2.1;
  t.inertia = Vec3(0.3, 0.9, 1.0);
  t.bounding_radius = 1.0;
  return t;
}

// n spheres with radii in [0.5, 1.5) mm; bodies appended in the order of `gids`.
Scenario spheres(const std::vector<int>& gids) {
  Scenario s(test_material(1e7, 1.5, 0.3, 2650.0));
  s.add_template(three_pebbles());
  for (int g : gids) {
    const double r = 1e-3 * (0.5 + dem::core::counter_uniform(9, 1, g, 0));
    const std::size_t b = s.add_sphere(Vec3(0.01 * g, 0, 0), r);
    s.state.bodies.gid[b] = g;
  }
  return s;
}

}  // namespace

TEST_CASE("replacing spheres by clumps conserves the solid volume and mass to 1e-9",
          "[clump][replacement]") {
  std::vector<int> gids;
  for (int g = 1; g <= 500; ++g) gids.push_back(g);
  Scenario s = spheres(gids);
  double sphere_volume = 0.0;
  for (double r : s.state.bodies.scale) sphere_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  CHECK(dem::core::replace_spheres_with_clumps(s.state, 1, ClumpMatch::volume, 3) == 500);
  const auto& bd = s.state.bodies;
  const auto& t = s.state.templates[1];
  double clump_volume = 0.0, mass = 0.0;
  for (std::size_t b = 0; b < bd.size(); ++b) {
    REQUIRE(bd.tmpl[b] == 1);
    clump_volume += std::pow(bd.scale[b], 3) * t.volume;
    mass += bd.mass[b];
    CHECK(bd.inertia[b][1] == Approx(2650.0 * std::pow(bd.scale[b], 5) * 0.9).epsilon(1e-12));
  }
  CHECK(std::fabs(clump_volume - sphere_volume) < 1e-9 * sphere_volume);
  CHECK(std::fabs(mass - 2650.0 * sphere_volume) < 1e-9 * mass);
  // The pebbles were laid out for the clumps (three per body) and a rebuild is due.
  CHECK(s.state.pebbles.x.size() == 3 * bd.size());
  CHECK(s.state.force_rebuild);
}

TEST_CASE("a bounding-radius replacement makes the clump's bounding radius the sphere's radius",
          "[clump][replacement]") {
  Scenario s = spheres({4, 8, 15});
  const std::vector<double> r = s.state.bodies.scale;
  dem::core::replace_spheres_with_clumps(s.state, 1, ClumpMatch::bounding_radius, 3);
  for (std::size_t b = 0; b < 3; ++b)
    CHECK(s.state.bodies.scale[b] * s.state.templates[1].bounding_radius == Approx(r[b]).epsilon(1e-15));
}

TEST_CASE("a gid gets the same clump whatever the order and split of the bodies",
          "[clump][replacement]") {
  Scenario all = spheres({1, 2, 3, 4, 5, 6, 7, 8});
  Scenario part_a = spheres({7, 2, 5});     // another "rank", other order
  Scenario part_b = spheres({8, 6, 4, 3, 1});
  for (Scenario* s : {&all, &part_a, &part_b})
    dem::core::replace_spheres_with_clumps(s->state, 1, ClumpMatch::volume, 42);
  for (Scenario* s : {&part_a, &part_b}) {
    const auto& bd = s->state.bodies;
    for (std::size_t b = 0; b < bd.size(); ++b) {
      const std::size_t ref = all.index_of(bd.gid[b]);
      CHECK(bd.q[b].coeffs() == all.state.bodies.q[ref].coeffs());
      CHECK(bd.scale[b] == all.state.bodies.scale[ref]);
      CHECK(bd.mass[b] == all.state.bodies.mass[ref]);
    }
  }
  // A different seed turns them differently.
  Scenario other = spheres({1, 2, 3, 4, 5, 6, 7, 8});
  dem::core::replace_spheres_with_clumps(other.state, 1, ClumpMatch::volume, 43);
  CHECK(other.state.bodies.q[0].coeffs() != all.state.bodies.q[0].coeffs());
}

TEST_CASE("random orientations are unit quaternions, uniform on the rotation group",
          "[clump][replacement]") {
  // For a uniform rotation R, E[R e] = 0 and E[(R e)_z^2] = 1/3 for any unit vector e.
  const int n = 20000;
  Vec3 mean = Vec3::Zero();
  double zz = 0.0;
  for (int g = 1; g <= n; ++g) {
    const dem::core::Quat q = dem::core::random_orientation(17, g);
    REQUIRE(std::fabs(q.squaredNorm() - 1.0) < 1e-14);
    const Vec3 e = q * Vec3::UnitX();
    mean += e / n;
    zz += e.z() * e.z() / n;
  }
  CHECK(mean.norm() < 0.03);  // ~ 4 standard errors of 1/sqrt(3 n)
  CHECK(zz == Approx(1.0 / 3.0).margin(0.01));
}
