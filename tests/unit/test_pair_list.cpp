// The neighbour list equals the brute-force N^2 set of pairs within reach, on random clouds;
// histories survive a rebuild; pass 1 visits only the rows with pairs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <utility>

#include "core/counter_rng.hpp"
#include "core/errors.hpp"
#include "core/forces.hpp"
#include "core/pair_list.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;

namespace {

std::set<std::pair<long, long>> brute_force_pairs(const dem::core::PebbleStore& pb, double skin) {
  std::set<std::pair<long, long>> out;
  for (std::size_t i = 0; i < pb.size(); ++i)
    for (std::size_t j = i + 1; j < pb.size(); ++j) {
      const double reach = pb.r[i] + pb.r[j] + skin;
      if ((pb.x[i] - pb.x[j]).squaredNorm() < reach * reach)
        out.insert({std::min(pb.key[i], pb.key[j]), std::max(pb.key[i], pb.key[j])});
    }
  return out;
}

}  // namespace

TEST_CASE("neighbour list equals the brute-force pair set on random clouds", "[unit][neighbors]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    dem::testing::Scenario s(dem::testing::test_material(1e7, 1.5, 0.3));
    const int n = 1500;
    for (int k = 0; k < n; ++k) {
      // Polydisperse cloud; a dense core and a sparse halo so that cells are uneven.
      const double spread = k % 5 == 0 ? 0.5 : 0.1;
      Vec3 x;
      for (int d = 0; d < 3; ++d) x[d] = spread * dem::core::counter_uniform(seed, 9, k, d);
      const double r = 0.002 + 0.004 * dem::core::counter_uniform(seed, 9, k, 7);
      s.add_sphere(x, r);
    }
    s.state.skin = 0.003;
    s.start();
    const auto& pb = s.state.pebbles;
    std::set<std::pair<long, long>> listed;
    for (std::size_t i = 0; i < pb.size(); ++i)
      for (int p = s.state.pairs.first[i]; p < s.state.pairs.first[i + 1]; ++p) {
        const long ki = pb.key[i], kj = pb.key[s.state.pairs.partner[p]];
        CHECK(ki < kj);  // oriented lower key first
        listed.insert({ki, kj});
      }
    CHECK(listed.size() == s.state.pairs.size());  // no pair twice
    CHECK(listed == brute_force_pairs(pb, s.state.skin));
  }
}

TEST_CASE("neighbour list with two size classes equals the brute-force pair set",
          "[unit][neighbors]") {
  // A footing bed in a fill stage: a few large spheres poured over many small pebbles, so the
  // small ones get cells of their own size and the large ones search a wider cube.
  dem::testing::Scenario s(dem::testing::test_material(1e7, 1.5, 0.3));
  const std::uint64_t seed = 5;
  for (int k = 0; k < 3000; ++k) {
    const bool big = k % 60 == 0;
    Vec3 x;
    for (int d = 0; d < 3; ++d) x[d] = 0.2 * dem::core::counter_uniform(seed, 9, k, d);
    const double r = big ? 0.012 + 0.005 * dem::core::counter_uniform(seed, 9, k, 7)
                         : 0.0015 + 0.0015 * dem::core::counter_uniform(seed, 9, k, 7);
    s.add_sphere(x, r);
  }
  s.state.skin = 0.001;
  s.start();
  const auto& pb = s.state.pebbles;
  const double r_small = dem::core::pair_search_small_radius(pb, s.state.skin);
  CHECK(r_small < 0.5 * pb.r_max);  // the two classes are in use
  std::set<std::pair<long, long>> listed;
  for (std::size_t i = 0; i < pb.size(); ++i)
    for (int p = s.state.pairs.first[i]; p < s.state.pairs.first[i + 1]; ++p) {
      const long ki = pb.key[i], kj = pb.key[s.state.pairs.partner[p]];
      CHECK(ki < kj);
      if (p > s.state.pairs.first[i]) CHECK(pb.key[s.state.pairs.partner[p - 1]] < kj);  // by key
      listed.insert({ki, kj});
    }
  CHECK(listed.size() == s.state.pairs.size());
  const auto expected = brute_force_pairs(pb, s.state.skin);
  CHECK(listed == expected);
  // Pairs with a large pebble are among them (the wide search found them).
  std::set<long> large;
  for (std::size_t i = 0; i < pb.size(); ++i)
    if (pb.r[i] > r_small) large.insert(pb.key[i]);
  CHECK(std::count_if(expected.begin(), expected.end(), [&](const auto& pr) {
          return large.count(pr.first) > 0 || large.count(pr.second) > 0;
        }) > 0);
}

TEST_CASE("one size of pebble: one cell size", "[unit][neighbors]") {
  dem::testing::Scenario s(dem::testing::test_material(1e7, 1.5, 0.3));
  for (int k = 0; k < 200; ++k)
    s.add_sphere(Vec3(0.01 * (k % 10), 0.01 * ((k / 10) % 10), 0.01 * (k / 100)), 0.004);
  s.state.skin = 0.001;
  s.start();
  CHECK(dem::core::pair_search_small_radius(s.state.pebbles, s.state.skin) == s.state.pebbles.r_max);
}

TEST_CASE("pass 1 visits only the rows with pairs; each side's body gets the pair's force",
          "[unit][neighbors]") {
  using dem::core::Vec3;
  dem::testing::Scenario s(dem::testing::test_material(1e7, 1.5, 0.3));
  s.state.gravity = Vec3::Zero();
  // Two rods of three pebbles along x, end to end: only the end pebbles (0.02 and 0.03) meet.
  const int t = s.add_template(
      dem::testing::rod_template("rod", {-0.02, 0.0, 0.02}, 0.01, Vec3(2.0e-9, 1.0e-8, 1.0e-8)));
  s.add_clump(t, Vec3(0, 0, 0), 1.0);
  s.add_clump(t, Vec3(0.05, 0, 0), 1.0, dem::core::Quat::Identity(), Vec3(-0.01, 0, 0));
  s.start();
  s.step(5);
  const auto& pl = s.state.pairs;
  const auto& pb = s.state.pebbles;
  REQUIRE(pl.size() == 1);
  REQUIRE(pl.row_order.size() == 1);
  const int i = pl.row_order[0];
  CHECK(pl.first[i + 1] - pl.first[i] == 1);
  CHECK(pl.touching[0] != 0);
  const int b1 = pb.body[i], b2 = pb.body[pl.partner[0]];
  CHECK(pl.body_sum[b2].force == pl.force[0]);  // the one pair's force, on side 2
  CHECK(pl.body_sum[b1].force == -pl.force[0]);
  CHECK(pl.force[0].norm() > 0.0);
  // Pebbles changed without a rebuild: pass 1 refuses the list.
  s.state.pairs.first.pop_back();
  CHECK_THROWS_AS(dem::core::compute_pair_forces(s.state), dem::core::InvariantError);
}

TEST_CASE("the per-pair constants name the partner's body and R1 + R2, renewed at every rebuild",
          "[unit][neighbors]") {
  using dem::core::Vec3;
  dem::testing::Scenario s(dem::testing::test_material(1e7, 1.5, 0.3));
  // A falling cloud of two sizes: pairs come and go, bodies are reordered at the rebuilds.
  for (int k = 0; k < 120; ++k)
    s.add_sphere(Vec3(0.011 * (k % 6), 0.011 * ((k / 6) % 5), 0.011 * (k / 30)),
                 k % 3 == 0 ? 0.006 : 0.004);
  s.state.skin = 0.002;
  s.start();
  auto check_constants = [&] {
    const auto& pl = s.state.pairs;
    const auto& pb = s.state.pebbles;
    REQUIRE(pl.partner_body.size() == pl.size());
    REQUIRE(pl.radius_sum.size() == pl.size());
    std::size_t wrong = 0;
    for (std::size_t i = 0; i + 1 < pl.first.size(); ++i)
      for (int p = pl.first[i]; p < pl.first[i + 1]; ++p) {
        const int j = pl.partner[p];
        if (pl.partner_body[p] != pb.body[j] || pl.radius_sum[p] != pb.r[i] + pb.r[j]) ++wrong;
      }
    CHECK(wrong == 0);
    return pl.size();
  };
  CHECK(check_constants() > 0);
  const long rebuilds_before = s.state.rebuilds;
  s.step(3000);
  CHECK(s.state.rebuilds > rebuilds_before);
  check_constants();
  // Constants of another list: pass 1 refuses them.
  s.state.pairs.radius_sum.pop_back();
  CHECK_THROWS_AS(dem::core::compute_pair_forces(s.state), dem::core::InvariantError);
}
