// Pass 1's pair force (core/pair_list.hpp): the force on side 2 and its moments about both bodies'
// centres, formed at the contact point in the middle of the overlap (MODELS.md a.1) and added
// into the bodies' sums; the contact point that output recomputes (pair_contact) is the one pass
// 1 used. And the canonical order of those sums: the same bits whatever the array order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <map>

#include "core/forces.hpp"
#include "core/pair_list.hpp"
#include "core/pebble_store.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

TEST_CASE("pair force: side 2's moment about its own centre, at the middle of the overlap",
          "[unit][pair]") {
  Scenario s(dem::testing::damped_test_material());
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

  const Vec3 force = pl.force[0];
  REQUIRE(force.norm() > 0.0);
  const std::size_t b1 = s.index_of(pb.key[i] >> 16), b2 = s.index_of(pb.key[j] >> 16);
  // The gather (no gravity, no walls, one pair): body 2 gets +F and its moment about its own
  // centre, body 1 -F and the moment of -F about its own centre (pass 1 forms the levers along
  // the normal, so to round-off).
  const Vec3 torque2 = (c.point - pb.x[j]).cross(force);
  const Vec3 torque1 = -(c.point - pb.x[i]).cross(force);
  CHECK(st.bodies.f[b2] == force);
  CHECK(st.bodies.f[b1] == -force);
  CHECK((st.bodies.t[b2] - torque2).norm() <= 1e-12 * force.norm() * r2);
  CHECK((st.bodies.t[b1] - torque1).norm() <= 1e-12 * force.norm() * r2);
  // A moment that is not zero: the shear force of the sliding, spinning pair has a lever.
  CHECK(torque2.norm() > 1e-6 * force.norm() * r2);
}

TEST_CASE("pair force on clumps: each body's moment about its own centre, levers off-centre",
          "[unit][pair]") {
  Scenario s(dem::testing::damped_test_material());
  s.state.gravity = Vec3::Zero();
  const int t = s.add_template(
      dem::testing::rod_template("rod", {-0.012, 0.012}, 0.01, Vec3(2.0e-9, 8.0e-9, 8.0e-9)));
  // Two rods, turned, whose end pebbles overlap by about 1 mm; sliding and spinning.
  const dem::core::Quat q1(Eigen::AngleAxisd(0.3, Vec3(0, 0, 1).normalized()));
  const dem::core::Quat q2(Eigen::AngleAxisd(-0.7, Vec3(1, 1, 0).normalized()));
  const Vec3 end1 = q1 * Vec3(0.012, 0, 0), end2 = q2 * Vec3(-0.012, 0, 0);
  const Vec3 n = Vec3(1.0, 2.0, 2.0) / 3.0;
  const Vec3 x1(0.1, 0.2, 0.3);
  const Vec3 x2 = x1 + end1 + (0.02 - 0.001) * n - end2;
  const std::size_t first = s.add_clump(t, x1, 1.0, q1, Vec3(0.0, 0.3, -0.1), Vec3(1, 2, -3));
  const std::size_t second = s.add_clump(t, x2, 1.0, q2, Vec3(0.2, -0.1, 0.0), Vec3(3, -1, 2));
  (void)first;
  (void)second;
  s.start();
  s.step(3);
  const auto& st = s.state;
  const auto& pl = st.pairs;
  const auto& pb = st.pebbles;
  std::size_t touching = 0;
  for (std::size_t p = 0; p < pl.size(); ++p) touching += pl.touching[p] != 0;
  REQUIRE(touching == 1);
  for (std::size_t i = 0; i < pb.size(); ++i)
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p) {
      if (!pl.touching[p]) continue;
      const int j = pl.partner[p];
      const Vec3 xc = dem::core::pair_contact(pb.x[i], pb.r[i], pb.x[j], pb.r[j]).point;
      const Vec3 force = pl.force[p];
      REQUIRE(force.norm() > 0.0);
      const int b1 = pb.body[i], b2 = pb.body[j];
      // Levers from the body centres, not from the pebbles', where pass 1 found them: the step
      // has moved the bodies since (by dt v), the pebbles not.
      auto centre = [&](int b) { return Vec3(st.bodies.x[b] - st.dt * st.bodies.v[b]); };
      const Vec3 torque2 = (xc - centre(b2)).cross(force);
      const Vec3 torque1 = -(xc - centre(b1)).cross(force);
      CHECK(st.bodies.f[b2] == force);
      CHECK(st.bodies.f[b1] == -force);
      const double scale = force.norm() * 0.02;
      CHECK((st.bodies.t[b2] - torque2).norm() <= 1e-12 * scale);
      CHECK((st.bodies.t[b1] - torque1).norm() <= 1e-12 * scale);
      CHECK(torque2.norm() > 0.1 * scale);  // the offset makes a real lever
    }
}

namespace {

// Pass 1 on the lists made afresh for the bodies put in `order` in the arrays, from the histories
// `saved` (pass 1 moves them on); returns each body's pair sums (force, moment) by gid.
std::map<dem::core::Gid, std::pair<Vec3, Vec3>> sums_in_array_order(
    dem::core::State& st, const std::vector<std::size_t>& order,
    const std::vector<dem::core::KeyedHistory>& saved) {
  using namespace dem::core;
  st.bodies.permute(order);
  layout_pebbles(st.pebbles, st.bodies, st.templates);
  build_pair_list(st.pairs, st.pebbles, st.skin, st.grid);
  restore_histories(st.pairs, st.pebbles, saved);
  update_pair_constants(st);
  order_rows(st.pairs, st.pebbles, st.pebbles.x);
  compute_pair_forces(st);
  std::map<Gid, std::pair<Vec3, Vec3>> out;
  for (std::size_t b = 0; b < st.bodies.size(); ++b)
    out[st.bodies.gid[b]] = {st.pairs.body_sum[b].force, st.pairs.body_sum[b].torque};
  return out;
}

}  // namespace

TEST_CASE("pair sums in canonical order: the same bits whatever the array order of the bodies",
          "[unit][pair]") {
  auto mat = dem::testing::test_material(5e6, 1.5, 0.4);
  Scenario s(mat);
  // A jostled pile of two sizes of clumps and spheres: bodies with many contacts on both sides.
  const int t = s.add_template(
      dem::testing::rod_template("rod", {-0.006, 0.006}, 0.008, Vec3(2.0e-9, 6.0e-9, 6.0e-9)));
  for (int k = 0; k < 64; ++k) {
    const Vec3 x(0.018 * (k % 4) + 0.001 * (k % 3), 0.018 * ((k / 4) % 4),
                 0.018 * (k / 16) + 0.0007 * (k % 5));
    const std::size_t b = k % 4 == 1 ? s.add_clump(t, x, 1.0)
                                     : s.add_sphere(x, k % 3 == 0 ? 0.0105 : 0.0095,
                                                    Vec3(0.01 * (k % 7), -0.02 * (k % 3), 0.0));
    s.state.bodies.w[b] = Vec3(0.5 * (k % 4), 0.0, -0.3 * (k % 2));
  }
  s.state.skin = 0.002;
  s.start();
  s.step(3);  // contacts with histories, before the overlaps push the pile apart
  const std::size_t n = s.state.bodies.size();
  std::vector<std::size_t> same(n), reversed(n), shuffled(n);
  for (std::size_t b = 0; b < n; ++b) same[b] = b, reversed[b] = n - 1 - b, shuffled[b] = (b * 37) % n;
  const auto saved = dem::core::save_histories(s.state.pairs, s.state.pebbles);
  REQUIRE(saved.size() > 40);
  const auto a = sums_in_array_order(s.state, same, saved);
  // Bodies whose sums take three touching pairs or more, on both sides.
  const auto& pl0 = s.state.pairs;
  const auto& pb0 = s.state.pebbles;
  std::vector<int> terms(n, 0);
  for (std::size_t i = 0; i < pb0.size(); ++i)
    for (int p = pl0.first[i]; p < pl0.first[i + 1]; ++p)
      if (pl0.touching[p]) ++terms[pb0.body[i]], ++terms[pb0.body[pl0.partner[p]]];
  const auto many = std::count_if(terms.begin(), terms.end(), [](int k) { return k >= 3; });
  REQUIRE(many > 20);
  for (const auto& order : {reversed, shuffled}) {
    const auto b = sums_in_array_order(s.state, order, saved);
    REQUIRE(b.size() == a.size());
    std::size_t differ = 0, loaded = 0;
    for (const auto& [gid, sum] : a) {
      loaded += sum.first.norm() > 0.0;
      differ += b.at(gid) != sum;
    }
    CHECK(loaded > 40);
    CHECK(differ == 0);
  }
  // And the rows are in the canonical order: (Morton code of the rebuild position of the body's
  // first pebble, key).
  const auto& pl = s.state.pairs;
  const auto& pb = s.state.pebbles;
  auto code = [&](int i) { return dem::core::lattice_morton(pb.x[pb.body_first[pb.body[i]]]); };
  for (std::size_t k = 1; k < pl.row_order.size(); ++k) {
    const int i = pl.row_order[k - 1], j = pl.row_order[k];
    const auto ci = code(i), cj = code(j);
    CHECK((ci < cj || (ci == cj && pb.key[i] < pb.key[j])));
  }
}

TEST_CASE("lattice Morton code: fixed in space, ordered along each axis, clamped far out",
          "[unit][pair]") {
  using dem::core::lattice_morton;
  const double h = 1.0 / 4096.0;  // the lattice's cell
  // Same cell, same code; the next cell along any axis, a higher code (below the origin too).
  const Vec3 corner(3 * h, -7 * h, 11 * h);
  CHECK(lattice_morton(corner + Vec3(0.25 * h, 0.5 * h, 0.75 * h)) == lattice_morton(corner));
  for (int a = 0; a < 3; ++a) {
    Vec3 next = corner;
    next[a] += h;
    CHECK(lattice_morton(next) > lattice_morton(corner));
  }
  // Two points in space, the same code on any rank: a function of the bits only, no bounding box.
  CHECK(lattice_morton(Vec3(1e6, 0, 0)) == lattice_morton(Vec3(300.0, 0, 0)));  // clamped
  CHECK(lattice_morton(Vec3(-1e6, 0, 0)) == lattice_morton(Vec3(-300.0, 0, 0)));
  CHECK(lattice_morton(Vec3(300.0, 0, 0)) > lattice_morton(Vec3(200.0, 0, 0)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(lattice_morton(Vec3(nan, 0, 0)) == lattice_morton(Vec3(-1e6, 0, 0)));
}
