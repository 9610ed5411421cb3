// The pair slot of pass 1 (core/pair_list.hpp): the force on side 2 and its moment about side 2's
// body centre, formed at the contact point in the middle of the overlap (MODELS.md a.1). The
// gather adds the slot as it is, so body 2's moment is the slot's moment bit for bit; the contact
// point that output recomputes (pair_contact) is the one pass 1 used.
#include <catch2/catch.hpp>

#include "core/pair_list.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

TEST_CASE("pair slot: side 2's moment about its own centre, at the middle of the overlap",
          "[unit][pair]") {
  auto mat = dem::testing::test_material(2e7, 1.5, 0.5);
  mat.damp_normal = 0.2;
  mat.damp_shear = 0.1;
  Scenario s(mat);
  s.state.gravity = Vec3::Zero();
  // Unequal spheres, overlapping by 1 mm along an oblique line, sliding and spinning.
  const double r1 = 0.01, r2 = 0.02;
  const Vec3 n = Vec3(1.0, 2.0, 2.0) / 3.0;
  const Vec3 x1(0.1, 0.2, 0.3);
  const Vec3 x2 = x1 + (r1 + r2 - 0.001) * n;
  s.add_sphere(x1, r1, Vec3(0.0, 0.3, -0.1));
  const std::size_t second = s.add_sphere(x2, r2, Vec3(0.2, -0.1, 0.0));
  s.state.bodies.w[second] = Vec3(3.0, -1.0, 2.0);
  s.start();
  s.step(3);

  const auto& st = s.state;
  const auto& pl = st.pairs;
  REQUIRE(pl.size() == 1);
  REQUIRE(pl.touching[0] != 0);
  const int i = 0, j = pl.partner[0];  // side 1 has the lower key (body gid)
  const auto& pb = st.pebbles;
  // The positions pass 1 used are still the pebbles' (bodies moved since, pebbles did not).
  const dem::core::PairContact c = dem::core::pair_contact(pb.x[i], pb.r[i], pb.x[j], pb.r[j]);
  const Vec3 d = pb.x[j] - pb.x[i];
  const double overlap = pb.r[i] + pb.r[j] - d.norm();
  REQUIRE(overlap > 0.0);  // still touching after the three steps
  CHECK((c.point - (pb.x[i] + (pb.r[i] - 0.5 * overlap) * d.normalized())).norm() < 1e-15);
  CHECK(c.overlap == Approx(overlap).epsilon(1e-12));

  const Vec3 force = pl.slot[0].force;
  REQUIRE(force.norm() > 0.0);
  const std::size_t b1 = s.index_of(pb.key[i] >> 16), b2 = s.index_of(pb.key[j] >> 16);
  CHECK(pl.slot[0].torque == (c.point - pb.x[j]).cross(force));  // bit for bit
  // The gather (no gravity, no walls, one pair): body 2 gets +F and the slot's moment, body 1
  // -F and the moment of -F about its own centre.
  CHECK(st.bodies.f[b2] == force);
  CHECK(st.bodies.t[b2] == pl.slot[0].torque);
  CHECK(st.bodies.f[b1] == -force);
  CHECK(st.bodies.t[b1] == -(c.point - pb.x[i]).cross(force));
  // A moment that is not zero: the shear force of the sliding, spinning pair has a lever.
  CHECK(pl.slot[0].torque.norm() > 1e-6 * force.norm() * r2);
}
