// Per-pair contact constants (core/pair_list.hpp PairStiffness): kn of eqs 1-4 and the dashpots'
// 2 sqrt(m_c kn), formed at each rebuild. A change of mass or E* with a forced rebuild (as a stage
// start makes) renews them; pass 1 refuses a list whose constants were not formed.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/errors.hpp"
#include "core/forces.hpp"
#include "core/linear_contact.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

namespace {
double expected_c_crit(double m1, double m2, double kn) {
  return 2.0 * std::sqrt(m1 * m2 / (m1 + m2) * kn);
}
}  // namespace

TEST_CASE("pair constants: formed at the rebuild, renewed when masses or E* change",
          "[unit][pair]") {
  const double emod = 2e7;
  Scenario s(dem::testing::test_material(emod, 1.5, 0.5));
  s.state.gravity = Vec3::Zero();
  const double r1 = 0.01, r2 = 0.02;
  s.add_sphere(Vec3(0.1, 0.1, 0.1), r1);
  s.add_sphere(Vec3(0.1 + r1 + r2 - 0.0005, 0.1, 0.1), r2);
  s.start();
  auto& st = s.state;
  REQUIRE(st.pairs.size() == 1);
  REQUIRE(st.pairs.stiffness.size() == 1);
  const double m1 = st.bodies.mass[s.index_of(1)], m2 = st.bodies.mass[s.index_of(2)];
  const double kn = dem::core::linear_kn_pair(emod, r1, r2);
  CHECK(st.pairs.stiffness[0].kn == Approx(kn).epsilon(1e-14));
  CHECK(st.pairs.stiffness[0].c_crit == Approx(expected_c_crit(m1, m2, kn)).epsilon(1e-14));

  // A stage that scales one body's mass and doubles E* (what begin_stage does: change, then a
  // forced rebuild).
  st.bodies.mass[s.index_of(2)] *= 4.0;
  for (auto& m : st.materials) m.emod *= 2.0;
  st.laws.build(st.materials, st.pair_overrides);
  st.force_rebuild = true;
  s.step(1);
  REQUIRE(st.pairs.size() == 1);
  CHECK(st.pairs.stiffness[0].kn == Approx(2.0 * kn).epsilon(1e-14));
  CHECK(st.pairs.stiffness[0].c_crit ==
        Approx(expected_c_crit(m1, 4.0 * m2, 2.0 * kn)).epsilon(1e-14));

  // Constants missing (a list built without them): pass 1 stops with an invariant error.
  st.pairs.stiffness.clear();
  CHECK_THROWS_AS(dem::core::compute_pair_forces(st), dem::core::InvariantError);
}
