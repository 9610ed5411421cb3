// MPI test of par::BlockPartition on 1, 2 or 3 ranks (mpirun -np N): METIS partitions of block
// grids give every block a valid owner, the same owners on every rank and on every call,
// balanced work and contiguous parts; a slab split of the same work is badly balanced; too many
// ranks for the blocks is a clear error on every rank. Failures are reduced over the ranks so
// every rank exits with the same code.
#include <catch2/catch.hpp>

#include "mpi_test_main.hpp"
#include <deque>
#include <numeric>

#include "core/errors.hpp"
#include "parallel/block_partition.hpp"

namespace {

using dem::testing::world_rank;
using dem::testing::world_size;
using dem::testing::same_on_every_rank;

using dem::core::str;
using dem::par::BlockGrid;
using dem::par::BlockPartition;
using dem::par::Vec3;

BlockGrid unit_grid(int nx, int ny, int nz) {
  BlockGrid grid;
  grid.lo = Vec3(-1.0, 0.0, 2.0);
  grid.block_size = Vec3(0.5, 0.25, 1.0);
  grid.dims = {nx, ny, nz};
  return grid;
}

// This rank's share of the global work per block: each block's work split as evenly as integers
// allow, starting at a rank that depends on the block (so the sum over ranks is the global work).
std::vector<std::int64_t> local_share(const std::vector<std::int64_t>& global) {
  const int rank = world_rank(), size = world_size();
  std::vector<std::int64_t> mine(global.size());
  for (std::size_t b = 0; b < global.size(); ++b) {
    const int turn = static_cast<int>((rank + b) % size);
    mine[b] = global[b] / size + (turn < global[b] % size ? 1 : 0);
  }
  return mine;
}

// Whether the blocks of `rank` form one connected set in the 26-neighbourhood (BFS).
bool part_is_connected(const BlockPartition& partition, int rank) {
  const std::vector<int> blocks = partition.blocks_of(rank);
  if (blocks.empty()) return false;
  std::vector<char> seen(partition.owner().size(), 0);
  std::deque<int> queue = {blocks.front()};
  seen[blocks.front()] = 1;
  std::size_t reached = 0;
  while (!queue.empty()) {
    const int b = queue.front();
    queue.pop_front();
    ++reached;
    partition.grid().for_each_neighbour(b, [&](int other) {
      if (partition.owner()[other] == rank && !seen[other]) {
        seen[other] = 1;
        queue.push_back(other);
      }
    });
  }
  return reached == blocks.size();
}

// Checks that hold for any partition of `grid` over the world's ranks.
void check_valid_partition(const BlockPartition& partition, const BlockGrid& grid) {
  const int size = world_size();
  CHECK(same_on_every_rank(partition.owner()));  // the only collective here: first
  CHECK(partition.owner().size() == std::size_t(grid.count()));
  if (partition.owner().size() != std::size_t(grid.count())) return;
  CHECK(partition.nranks() == size);
  for (const int rank : partition.owner()) CHECK((rank >= 0 && rank < size));
  for (int r = 0; r < size; ++r) {
    INFO("rank " << r);
    CHECK_FALSE(partition.blocks_of(r).empty());
    if (partition.method() == BlockPartition::Method::metis_contiguous)
      CHECK(part_is_connected(partition, r));
    const std::vector<int> neighbours = partition.neighbour_ranks(r);
    CHECK(std::find(neighbours.begin(), neighbours.end(), r) == neighbours.end());
    if (size > 1) CHECK_FALSE(neighbours.empty());
    for (const int s : neighbours) {
      const std::vector<int> back = partition.neighbour_ranks(s);
      CHECK(std::find(back.begin(), back.end(), r) != back.end());
    }
  }
  for (int b = 0; b < grid.count(); b += 7)
    CHECK(partition.rank_of(grid.centre(b)) == partition.owner()[b]);
  if (size == 1 && partition.method() != BlockPartition::Method::slabs)
    CHECK(partition.method() == BlockPartition::Method::single_rank);
}

// What a cut makes ghosts of, in work: the work of both blocks of every cut face.
std::int64_t work_at_cut_faces(const BlockPartition& partition,
                               const std::vector<std::int64_t>& work) {
  const BlockGrid& grid = partition.grid();
  std::int64_t sum = 0;
  for (int b = 0; b < grid.count(); ++b) {
    const auto cb = grid.cell(b);
    grid.for_each_neighbour(b, [&](int other) {
      const auto co = grid.cell(other);
      const int axes = (cb[0] != co[0]) + (cb[1] != co[1]) + (cb[2] != co[2]);
      if (other > b && axes == 1 && partition.owner()[b] != partition.owner()[other])
        sum += work[b] + work[other];
    });
  }
  return sum;
}

}  // namespace

TEST_CASE("block grids have about 100 blocks per rank and edges of at least the minimum",
          "[mpi][partition]") {
  for (const int nranks : {1, 2, 3, 64}) {
    for (const Vec3& hi : {Vec3(1.0, 1.0, 1.0), Vec3(0.2, 0.3, 2.5), Vec3(4.0, 0.05, 1.0)}) {
      INFO("nranks " << nranks << ", box " << hi.transpose());
      const BlockGrid grid = dem::par::make_block_grid({Vec3::Zero(), hi, 0.004, nranks});
      CHECK(grid.count() >= 50 * nranks);
      CHECK(grid.count() <= 400 * nranks);
      for (int d = 0; d < 3; ++d) {
        CHECK(grid.block_size[d] >= 0.004);
        CHECK(grid.block_size[d] * grid.dims[d] == Approx(hi[d]).epsilon(1e-12));
      }
    }
  }
  // The minimum edge allows only 3 x 3 x 3 blocks; the cap limits a large rank count.
  const BlockGrid coarse = dem::par::make_block_grid({Vec3::Zero(), Vec3::Ones(), 0.3, 3});
  CHECK(coarse.dims == std::array<int, 3>{3, 3, 3});
  const BlockGrid capped =
      dem::par::make_block_grid({Vec3::Zero(), Vec3::Ones(), 1e-4, 1000, 100, 5000});
  CHECK(capped.count() <= 5000);
  CHECK(capped.count() >= 1000);
  CHECK_THROWS_AS(dem::par::make_block_grid({Vec3::Zero(), Vec3(1, 0, 1), 0.1, 1}),
                  dem::core::InputError);
  CHECK_THROWS_AS(dem::par::make_block_grid({Vec3::Zero(), Vec3::Ones(), 0.0, 1}),
                  dem::core::InputError);
}

TEST_CASE("block_of clamps positions outside the box to the nearest boundary block",
          "[mpi][partition]") {
  const BlockGrid grid = unit_grid(4, 3, 2);
  for (int b = 0; b < grid.count(); ++b) CHECK(grid.block_of(grid.centre(b)) == b);
  CHECK(grid.block_of(Vec3(-100.0, -100.0, -100.0)) == 0);
  CHECK(grid.block_of(Vec3(100.0, 100.0, 100.0)) == grid.count() - 1);
  CHECK(grid.block_of(Vec3(1.0, 0.75, 4.0)) == grid.count() - 1);  // the upper corner itself
  CHECK(grid.block_of(Vec3(std::nan(""), 0.3, 2.5)) == grid.index(0, 1, 0));
}

TEST_CASE("a uniform 8x8x8 grid gets balanced, contiguous parts, the same on every rank and call",
          "[mpi][partition]") {
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    const BlockGrid grid = unit_grid(8, 8, 8);
    const std::vector<std::int64_t> work(grid.count(), 10);
    const BlockPartition first = BlockPartition::partition(MPI_COMM_WORLD, grid, local_share(work));
    check_valid_partition(first, grid);
    INFO("method " << int(first.method()));
    CHECK(first.imbalance(work) < 1.022);  // METIS asked for 1.02 (block_partition.cpp)
    if (world_size() > 1) CHECK(first.method() == BlockPartition::Method::metis_contiguous);

    // Called again, or with the same global work held differently by the ranks: the same owners.
    const BlockPartition again = BlockPartition::partition(MPI_COMM_WORLD, grid, local_share(work));
    CHECK(again == first);
    std::vector<std::int64_t> all_on_last(grid.count(), 0);
    if (world_rank() == world_size() - 1) all_on_last = work;
    CHECK(BlockPartition::partition(MPI_COMM_WORLD, grid, all_on_last) == first);
  }
}

TEST_CASE("work in the bottom quarter of a tall box is balanced by METIS, not by z slabs, and "
          "its cut through the work stays short",
          "[mpi][partition]") {
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    const BlockGrid grid = unit_grid(8, 8, 16);
    std::vector<std::int64_t> work(grid.count(), 0);
    for (int b = 0; b < grid.count(); ++b)
      if (grid.cell(b)[2] < grid.dims[2] / 4) work[b] = 200 + (b * 37) % 101;  // settled pebbles
    const BlockPartition metis = BlockPartition::partition(MPI_COMM_WORLD, grid, local_share(work));
    check_valid_partition(metis, grid);
    CHECK(metis.imbalance(work) < 1.022);  // uneven blocks too (1.05 failed this on 2-5 ranks)

    const BlockPartition slabs = BlockPartition::slabs(world_size(), grid, 2);
    check_valid_partition(slabs, grid);
    CHECK(slabs.method() == BlockPartition::Method::slabs);
    CHECK(part_is_connected(slabs, world_rank()));
    if (world_size() > 1) CHECK(slabs.imbalance(work) > 1.9);  // the lowest slab holds it all

    // The cut stays short in the bed (edge weights from the work, block_partition.cpp): at most
    // 30 % more work at cut faces than straight planes across x, which balance only where the
    // rank count divides the 8 columns. With edge weight 1 the cut bent through the bed to
    // balance it: 2.6 and 1.7 times the planes' on 2 and 3 ranks.
    const BlockPartition planes = BlockPartition::slabs(world_size(), grid, 0);
    INFO("work at cut faces: METIS " << work_at_cut_faces(metis, work) << ", planes across x "
                                    << work_at_cut_faces(planes, work));
    CHECK(work_at_cut_faces(metis, work) <= 1.3 * work_at_cut_faces(planes, work));
  }
}

TEST_CASE("a brick grid splits each axis evenly with the least cut area; edge cut counts "
          "split neighbour pairs",
          "[mpi][partition]") {
  // Not collective: the same on every rank count. 12 ranks on 12x6x4 unit blocks (box 12 x 6 x
  // 4): 3x2x2 cuts 2*24 + 1*48 + 1*72 = 168, as 6x2x1 and 4x3x1 do; 12x1x1 264. The first of
  // the least (px increasing) is 3x2x2: 4 x 3 x 2 blocks each.
  BlockGrid grid = unit_grid(12, 6, 4);
  grid.block_size = Vec3::Ones();
  const BlockPartition bricks = BlockPartition::bricks(12, grid);
  CHECK(bricks.method() == BlockPartition::Method::bricks);
  for (int r = 0; r < 12; ++r) {
    const std::vector<int> blocks = bricks.blocks_of(r);
    REQUIRE(blocks.size() == 4u * 3u * 2u);
    const auto c0 = grid.cell(blocks.front()), c1 = grid.cell(blocks.back());
    CHECK(c1[0] - c0[0] == 3);
    CHECK(c1[1] - c0[1] == 2);
    CHECK(c1[2] - c0[2] == 1);
  }
  // Two slabs of a 4x3x2 grid cut between i = 1 and i = 2: pairs (j, j') and (k, k') adjacent:
  // (2 + 3 + 2) * (2 + 2) = 28.
  CHECK(BlockPartition::slabs(2, unit_grid(4, 3, 2), 0).edge_cut() == 28);
  CHECK(BlockPartition::slabs(1, unit_grid(4, 3, 2), 0).edge_cut() == 0);
  CHECK_THROWS_WITH(BlockPartition::bricks(7, unit_grid(2, 2, 2)),
                    Catch::Contains("7 ranks but only 8 blocks in a brick grid"));
}

TEST_CASE("more ranks than blocks is a clear error on every rank", "[mpi][partition]") {
  const int size = world_size();
  DYNAMIC_SECTION("on " << size << " ranks") {
    if (size > 1) {
      const BlockGrid tiny = unit_grid(size - 1, 1, 1);
      const std::vector<std::int64_t> work(tiny.count(), 1);
      const std::string expected = str(size, " ranks but only ", size - 1, " blocks");
      CHECK_THROWS_WITH(BlockPartition::partition(MPI_COMM_WORLD, tiny, work),
                        Catch::Contains(expected) && Catch::Contains("use fewer ranks"));
      CHECK_THROWS_AS(BlockPartition::partition(MPI_COMM_WORLD, tiny, work), dem::core::InputError);
    }
    CHECK_THROWS_WITH(BlockPartition::slabs(size + 1, unit_grid(4, 4, size), 2),
                      Catch::Contains(str(size + 1, " ranks but only ", size, " blocks")));
    // As many ranks as blocks is fine, and the ranks are still in step after the errors.
    const BlockGrid exact = unit_grid(size, 1, 1);
    const BlockPartition partition =
        BlockPartition::partition(MPI_COMM_WORLD, exact, std::vector<std::int64_t>(size, 0));
    check_valid_partition(partition, exact);
  }
}

TEST_CASE("wrong weights on one rank make every rank throw instead of hanging",
          "[mpi][partition]") {
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    const BlockGrid grid = unit_grid(4, 4, 4);
    std::vector<std::int64_t> work(grid.count(), 1);
    if (world_rank() == world_size() - 1) work.pop_back();
    CHECK_THROWS_AS(BlockPartition::partition(MPI_COMM_WORLD, grid, work),
                    dem::core::InvariantError);
    std::vector<std::int64_t> negative(grid.count(), 1);
    if (world_rank() == 0) negative[5] = -1;
    CHECK_THROWS_AS(BlockPartition::partition(MPI_COMM_WORLD, grid, negative),
                    dem::core::InvariantError);
  }
}

TEST_CASE("a 40x40x40 grid partitions into valid contiguous parts", "[mpi][partition]") {
  DYNAMIC_SECTION("on " << world_size() << " ranks") {
    const BlockGrid grid = unit_grid(40, 40, 40);
    std::vector<std::int64_t> work(grid.count());
    for (int b = 0; b < grid.count(); ++b) work[b] = 50 + (b * 7919) % 61;
    const BlockPartition partition =
        BlockPartition::partition(MPI_COMM_WORLD, grid, local_share(work));
    INFO("METIS seconds on rank 0: " << partition.partition_seconds());
    check_valid_partition(partition, grid);
    CHECK(partition.imbalance(work) < 1.1);
    CHECK(partition.partition_seconds() >= 0.0);
    CHECK(BlockPartition::partition(MPI_COMM_WORLD, grid, local_share(work)) == partition);
  }
}
