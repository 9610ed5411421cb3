// numerics.sphere_orientation (State::track_sphere_orientation): with it off a sphere's
// quaternion keeps its initial value and the motion is bit for bit the motion with it on (the
// sphere's pebble is at its centre, its inertia isotropic); with it on the quaternion turns by
// the integrated spin.
#include <catch2/catch.hpp>

#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

namespace {
// Two spinning spheres that collide obliquely under gravity, on a floor.
void build(Scenario& s, bool track) {
  s.state.gravity = Vec3(0.0, 0.0, -9.81);
  s.state.track_sphere_orientation = track;
  const std::size_t a = s.add_sphere(Vec3(0.0, 0.0, 0.02), 0.01, Vec3(0.5, 0.0, 0.0));
  const std::size_t b = s.add_sphere(Vec3(0.0215, 0.003, 0.021), 0.012, Vec3(-0.4, 0.0, 0.0));
  s.state.bodies.w[a] = Vec3(1.0, -20.0, 3.0);
  s.state.bodies.w[b] = Vec3(-5.0, 2.0, 8.0);
  s.add_plane(Vec3::Zero(), Vec3(0.0, 0.0, 1.0));
  s.start();
}
}  // namespace

TEST_CASE("sphere orientation off: same motion bit for bit, quaternion unchanged",
          "[unit][integrator]") {
  auto mat = dem::testing::test_material(2e7, 1.5, 0.5);
  mat.damp_normal = 0.2;
  Scenario on(mat), off(mat);
  build(on, true);
  build(off, false);
  on.step(400);
  off.step(400);
  const auto &bon = on.state.bodies, &boff = off.state.bodies;
  // They touched: friction changed the spins.
  REQUIRE(bon.w[on.index_of(1)] != Vec3(1.0, -20.0, 3.0));
  for (dem::core::Gid g : {dem::core::Gid(1), dem::core::Gid(2)}) {
    const std::size_t i = on.index_of(g), k = off.index_of(g);
    CHECK(bon.x[i] == boff.x[k]);
    CHECK(bon.v[i] == boff.v[k]);
    CHECK(bon.w[i] == boff.w[k]);
    CHECK(boff.q[k].coeffs() == dem::core::Quat::Identity().coeffs());
    CHECK(bon.q[i].angularDistance(dem::core::Quat::Identity()) > 0.01);  // it has turned
  }
}
