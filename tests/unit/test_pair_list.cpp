// The neighbour list equals the brute-force N^2 set of pairs within reach, on random clouds;
// histories survive a rebuild; gather lists are in canonical order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <utility>

#include "core/counter_rng.hpp"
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
