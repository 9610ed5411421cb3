// MPI test of the modelled work per block (parallel/block_work.hpp) on 1, 2 or 3 ranks, on a
// lattice of spheres that every rank builds whole: a dense half (neighbours within reach, the
// rows along y bonded) and a sparse half (no pairs, no bonds).
//   - counting: summed over ranks and blocks, bodies and pebbles are counted once; pairs and bonds
//     once, plus once more for each one held by two ranks; on one rank the counts equal those of
//     the lists, and the sparse half has no pair or bond work;
//   - balancing: with bonds made costly, a re-partition on the work gives the ranks equal work
//     (within METIS's tolerance), so the ranks holding the bonded half own fewer bodies.
#include <mpi.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <vector>

#include "core/advance.hpp"
#include "core/state.hpp"
#include "mpi_test_main.hpp"
#include "parallel/block_work.hpp"
#include "parallel/mpi_collectives.hpp"
#include "parallel/mpi_halo.hpp"
#include "parallel/single_rank_halo.hpp"

namespace {

using namespace dem;
using core::Gid;
using core::Vec3;
using dem::testing::world_size;

constexpr double kRadius = 1e-3, kSkin = 2e-4;
constexpr int kNx = 16, kNy = 8, kNz = 8;  // x < kNx / 2: dense
constexpr double kDense = 2.05 * kRadius, kSparse = 3.0 * kRadius;  // gaps 0.05 r, r (skin 0.2 r)
// The dense half is centred on the sparse one across y and z, so that slabs across y cut it.
constexpr double kDenseOffset = 0.5 * (kNy - 1) * (kSparse - kDense);

Gid gid_of(int i, int j, int k) { return Gid((k * kNy + j) * kNx + i + 1); }
std::int64_t key_of(Gid g) { return static_cast<std::int64_t>(g) << 16; }
double x_of(int i) { return i < kNx / 2 ? i * kDense : (kNx / 2) * kDense + (i - kNx / 2 + 1) * kSparse; }

core::State make_lattice() {
  core::State s;
  core::Material solid;
  solid.name = "solid";
  solid.density = 2600.0;
  solid.emod = 1e7;
  s.materials = {solid};
  s.laws.build(s.materials, {});
  s.skin = kSkin;
  s.dt_control.automatic = false;
  s.dt_control.fixed_dt = s.dt = 1e-6;
  core::BondModel bond;
  bond.emod = 1e7;
  s.bond_models = {bond};
  const double mass = 2600.0 * 4.0 / 3.0 * 3.14159 * kRadius * kRadius * kRadius;
  const Vec3 inertia = Vec3::Constant(0.4 * mass * kRadius * kRadius);
  for (int k = 0; k < kNz; ++k)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const bool dense = i < kNx / 2;
        const double pitch = dense ? kDense : kSparse, offset = dense ? kDenseOffset : 0.0;
        s.bodies.append(gid_of(i, j, k), Vec3(x_of(i), offset + j * pitch, offset + k * pitch),
                        mass, inertia, kRadius, core::kSphereTemplate, 0);
        if (dense && j + 1 < kNy)  // bonded rows along y in the dense half
          s.bonds.bonds.push_back(core::make_bond(key_of(gid_of(i, j, k)), key_of(gid_of(i, j + 1, k)), 0));
      }
  s.bodies.n_owned = s.bodies.size();
  return s;
}

std::int64_t sum_of(const std::vector<std::int64_t>& v) {
  std::int64_t total = 0;
  for (const std::int64_t x : v) total += x;
  return total;
}

// Pairs and bonds this rank holds with one side a ghost (each is held by two ranks).
struct Shared {
  std::int64_t pairs = 0, bonds = 0;
};
Shared shared_items(const core::State& s) {
  const auto owned = [&](int p) {
    return p >= 0 && static_cast<std::size_t>(s.pebbles.body[p]) < s.bodies.n_owned;
  };
  Shared out;
  for (std::size_t i = 0; i + 1 < s.pairs.first.size(); ++i)
    for (int p = s.pairs.first[i]; p < s.pairs.first[i + 1]; ++p)
      out.pairs += owned(int(i)) != owned(s.pairs.partner[p]);
  for (std::size_t k = 0; k < s.bonds.size(); ++k)
    out.bonds += owned(s.bonds.pebble1[k]) != owned(s.bonds.pebble2[k]);
  return out;
}

}  // namespace

TEST_CASE("the modelled work counts every body and pebble once, every pair and bond once per rank "
          "that holds it",
          "[mpi][block_work]") {
  core::State whole = make_lattice();
  const std::int64_t n = static_cast<std::int64_t>(whole.bodies.size());
  par::MpiCollectives col(MPI_COMM_WORLD);
  const double reach = par::interaction_reach(whole, col);
  par::SingleRankHalo single;
  core::State one = whole;
  core::rebuild(one, single, col);  // every rank alike: the lists of one process
  REQUIRE(one.pairs.size() > 0);
  REQUIRE(one.bonds.size() == std::size_t(kNx / 2 * (kNy - 1) * kNz));

  // Slabs across y cut the bonded rows: pairs and bonds held by two ranks.
  core::State s = whole;
  par::MpiHalo halo(MPI_COMM_WORLD,
                    par::initial_partition(MPI_COMM_WORLD, s, reach, par::InitialSplit::slabs(1)),
                    reach);
  core::rebuild(s, halo, col);
  const par::BlockGrid& grid = halo.partition().grid();
  const auto global = [&](const core::State& st, const core::WorkModel& m, bool local) {
    std::vector<std::int64_t> w = par::block_work(st, grid, m, st.bodies.n_owned);
    if (local) return w;
    std::vector<std::int64_t> sum(w.size());
    MPI_Allreduce(w.data(), sum.data(), int(w.size()), MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    return sum;
  };
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    // Bodies and pebbles: each in the block of its centre, exactly as on one process.
    CHECK(global(s, {1, 0, 0, 0}, false) == global(one, {1, 0, 0, 0}, true));
    CHECK(sum_of(global(s, {0, 3, 0, 0}, false)) == 3 * n);
    // Pairs and bonds: those of one process, plus those held twice.
    const Shared shared = shared_items(s);
    const std::int64_t shared_pairs = col.sum(shared.pairs), shared_bonds = col.sum(shared.bonds);
    CHECK(shared_pairs % 2 == 0);
    CHECK(shared_bonds % 2 == 0);
    if (world_size() > 1) CHECK((shared_pairs > 0 && shared_bonds > 0));
    CHECK(sum_of(global(s, {0, 0, 1, 0}, false)) ==
          static_cast<std::int64_t>(one.pairs.size()) + shared_pairs / 2);
    CHECK(sum_of(global(s, {0, 0, 0, 1}, false)) ==
          static_cast<std::int64_t>(one.bonds.size()) + shared_bonds / 2);
    // The sparse half has neither pairs nor bonds: only its bodies weigh.
    const std::vector<std::int64_t> all = global(s, {1, 0, 7, 11}, false);
    const double sparse_from = (kNx / 2) * kDense + 0.5 * kSparse;
    std::int64_t sparse_work = 0, sparse_bodies = 0;
    for (int b = 0; b < grid.count(); ++b)
      if (grid.centre(b).x() - 0.5 * grid.block_size.x() > sparse_from) sparse_work += all[b];
    for (std::size_t b = 0; b < whole.bodies.size(); ++b)
      if (grid.centre(grid.block_of(whole.bodies.x[b])).x() - 0.5 * grid.block_size.x() > sparse_from)
        ++sparse_bodies;
    CHECK(sparse_bodies > 0);
    CHECK(sparse_work == sparse_bodies);
  }
}

TEST_CASE("a re-partition on the modelled work gives the ranks equal work, not equal bodies",
          "[mpi][block_work]") {
  core::State s = make_lattice();
  const std::int64_t n = static_cast<std::int64_t>(s.bodies.size());
  par::MpiCollectives col(MPI_COMM_WORLD);
  const double reach = par::interaction_reach(s, col);
  const core::WorkModel costly_bonds{1, 0, 0, 40};
  // The first partition, slabs across x, puts the bonded half on the first rank(s); the rebuild
  // after it sees the bonds.
  par::MpiHalo halo(MPI_COMM_WORLD,
                    par::initial_partition(MPI_COMM_WORLD, s, reach, par::InitialSplit::slabs(0)), reach,
                    par::RebalancePolicy{1.1, 0.0, 1.0, costly_bonds});
  core::rebuild(s, halo, col);
  core::rebuild(s, halo, col);
  const core::HaloStats stats = halo.stats();
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    const std::int64_t bodies = static_cast<std::int64_t>(s.bodies.n_owned);
    CHECK(col.sum(bodies) == n);
    if (world_size() == 1) {
      CHECK(stats.rebalances == 0);
    } else {
      CHECK(stats.rebalances == 1);
      CHECK(stats.last_imbalance_before > 1.5);  // the bonds on the first rank(s)
      CHECK(stats.last_imbalance_after < 1.1);
      // The work of the new owners, from their fresh lists: balanced within METIS's 5 %, a block
      // or so, and the bonds the new cut shares (computed, and counted, on both of its ranks;
      // the weights counted them once, on their old owners).
      const std::int64_t mine = sum_of(par::block_work(s, halo.partition().grid(), costly_bonds,
                                                       s.bodies.n_owned));
      const double mean = double(col.sum(mine)) / world_size();
      INFO("max work " << col.max(mine) << ", mean " << mean);
      CHECK(double(col.max(mine)) < 1.3 * mean);
      // Bodies are not balanced: some rank holds far fewer than an equal share.
      CHECK(double(col.min(bodies)) < 0.7 * double(n) / world_size());
    }
  }
}
