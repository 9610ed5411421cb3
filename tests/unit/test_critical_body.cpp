// The body that sets the critical time step (MODELS.md g.1), as `dem run` names it: the smallest
// sphere of a touching row, not its larger neighbours; the estimate is that body's own.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/advance.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;

TEST_CASE("the critical body is the one whose own step is the estimate", "[unit][timestep]") {
  dem::testing::Scenario s(dem::testing::test_material(1e7, 1.5, 0.3));
  s.state.gravity = Vec3::Zero();
  // Big, small, big, touching along x: the small sphere has the least mass per spring
  // (m ~ r^3, kn ~ r for a pair led by the smaller radius).
  s.add_sphere(Vec3(0.0, 0, 0), 0.01);
  s.add_sphere(Vec3(0.0139, 0, 0), 0.004);
  s.add_sphere(Vec3(0.0278, 0, 0), 0.01);
  s.start();
  const dem::core::CriticalBody c = dem::core::critical_body(s.state, s.collectives);
  const auto& bd = s.state.bodies;
  std::int64_t small_gid = -1;
  for (std::size_t b = 0; b < bd.n_owned; ++b)
    if (bd.mass[b] == *std::min_element(bd.mass.begin(), bd.mass.begin() + bd.n_owned))
      small_gid = bd.gid[b];
  CHECK(c.gid == small_gid);
  CHECK(c.material == 0);
  // The estimate is the limiting body's: with nothing fixed it equals the global minimum.
  CHECK(dem::core::estimate_critical_dt(s.state, s.collectives) == s.state.dt_critical);
  // A fixed body does not set the step: fix the small one and the limit moves to a big one.
  for (std::size_t b = 0; b < bd.n_owned; ++b)
    if (bd.gid[b] == small_gid) s.state.bodies.dof[b] = dem::core::kFixAll;
  const dem::core::CriticalBody c2 = dem::core::critical_body(s.state, s.collectives);
  CHECK(c2.gid != small_gid);
  CHECK(c2.gid >= 0);
}
