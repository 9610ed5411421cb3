// Spatial decomposition (DESIGN.md "Parallel decomposition"): the domain box is cut into a grid
// of blocks, and every block is owned by one rank. A rank owns the bodies whose centre lies in
// its blocks; a position outside the box belongs to the nearest boundary block (block_of clamps).
//
// BlockGrid: the blocks, in x-fastest order (index = (k * ny + j) * nx + i). make_block_grid
// chooses the dimensions from the box, a minimum block edge (a few interaction reaches, so ghosts
// only come from adjacent blocks) and the rank count: about kBlocksPerRank blocks per rank, at
// least one per rank where the minimum edge allows, never more than kMaxBlocks.
//
// BlockPartition: the owner (rank) of every block. partition() is collective: the per-block work
// of every rank is summed exactly (integer MPI_Allreduce), rank 0 partitions the block graph
// (26-neighbourhood; vertex weight = 32 x work + 1, so empty blocks count but weigh little; edge
// weight = 1 + the work of its two blocks, more for a shared face than for an edge or a corner, so
// that the cut avoids bodies, which become ghosts) with METIS_PartGraphKway (target part weights =
// the shares, equal unless given; fixed seed; contiguous parts where METIS manages, else plain
// k-way; a part METIS leaves empty takes one peripheral block of the largest part) and broadcasts
// the owners, so every rank holds the same vector; the same inputs give the same partition on
// every run. method() is metis_contiguous only when every part was checked to be connected.
// slabs() is a forced split by block index along one axis (for tests of partition independence).
// Errors are thrown on every rank together: InputError when there are more ranks than blocks
// (names both numbers), RuntimeFault when METIS fails (names its code). Lifetime: a partition is a
// value; a rebalance builds a new one. Units: SI (metres).
#pragma once
#include <mpi.h>

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace dem::par {

using core::Vec3;

constexpr int kBlocksPerRank = 100;  // DESIGN.md: about 50-200 blocks per rank
constexpr int kMaxBlocks = 1 << 22;  // keeps the block graph (26 edges a block) small for METIS

struct BlockGrid {
  Vec3 lo = Vec3::Zero();          // lower corner of the box
  Vec3 block_size = Vec3::Ones();  // edge lengths of one block, > 0
  std::array<int, 3> dims = {1, 1, 1};

  int count() const { return dims[0] * dims[1] * dims[2]; }
  int index(int i, int j, int k) const { return (k * dims[1] + j) * dims[0] + i; }
  std::array<int, 3> cell(int block) const {
    return {block % dims[0], (block / dims[0]) % dims[1], block / (dims[0] * dims[1])};
  }
  // The block that holds x; positions outside the box (or NaN) go to the nearest boundary block.
  int block_of(const Vec3& x) const;
  Vec3 centre(int block) const;
  // Calls visit(neighbour) for every block of the 26-neighbourhood of `block` (no periodicity),
  // in increasing block index.
  template <typename Visit>
  void for_each_neighbour(int block, Visit&& visit) const;
};

struct BlockGridRequest {
  Vec3 lo, hi;            // the box; hi > lo on every axis
  double min_block_edge;  // > 0, e.g. 2-4 interaction reaches
  int nranks;             // > 0
  int blocks_per_rank = kBlocksPerRank;
  int max_blocks = kMaxBlocks;
};

// The grid of cubic-ish blocks closest to the request: blocks of edge >= min_block_edge on every
// axis (the box is cut into whole blocks), the fewest blocks that reach blocks_per_rank * nranks
// (capped at max_blocks), or as many as the minimum edge allows. Throws InputError on a bad
// request.
BlockGrid make_block_grid(const BlockGridRequest& request);

class BlockPartition {
 public:
  enum class Method { single_rank, metis_contiguous, metis, slabs, bricks };

  // Collective over comm. local_weights: this rank's work per block (>= 0, one entry per block of
  // grid on every rank), e.g. its modelled work in each block (block_work.hpp). shares: the
  // fraction of the total weight each rank is to get (> 0, normalised here; the same on every
  // rank), e.g. in proportion to its measured speed; empty: equal shares.
  static BlockPartition partition(MPI_Comm comm, const BlockGrid& grid,
                                  std::span<const std::int64_t> local_weights,
                                  std::span<const double> shares = {});
  // Block b goes to rank floor(index of b along axis * nranks / dims[axis]). Not collective.
  static BlockPartition slabs(int nranks, const BlockGrid& grid, int axis);
  // A regular brick grid px x py x pz = nranks (the factorisation with the least cut area that
  // fits the block grid), blocks split evenly along each axis, ignoring the work: the baseline
  // METIS is compared with (bench/comm). Not collective.
  static BlockPartition bricks(int nranks, const BlockGrid& grid);

  const BlockGrid& grid() const { return grid_; }
  int nranks() const { return nranks_; }
  const std::vector<int>& owner() const { return owner_; }  // block -> rank
  int rank_of(const Vec3& x) const { return owner_[grid_.block_of(x)]; }
  std::vector<int> blocks_of(int rank) const;  // increasing block index
  // Ranks other than `rank` that own a block adjacent (26-neighbourhood) to one of its blocks,
  // increasing.
  std::vector<int> neighbour_ranks(int rank) const;
  // Adjacent (26-neighbourhood) block pairs owned by different ranks, each pair once.
  std::int64_t edge_cut() const;
  // The fraction of the weight each rank was given (sums to 1; equal unless partition() got
  // shares).
  const std::vector<double>& shares() const { return shares_; }
  // Per rank, the summed weights of its blocks.
  std::vector<std::int64_t> rank_weights(std::span<const std::int64_t> global_weights) const;
  // max over ranks of (summed weights of its blocks) / (its share x total weight): max / mean
  // for equal shares; 1 when all weights are 0.
  double imbalance(std::span<const std::int64_t> global_weights) const;

  Method method() const { return method_; }
  // Seconds rank 0 spent building the graph, in METIS and checking the parts; 0 without METIS.
  double partition_seconds() const { return partition_seconds_; }

  friend bool operator==(const BlockPartition& a, const BlockPartition& b) {
    return a.nranks_ == b.nranks_ && a.owner_ == b.owner_;
  }

 private:
  BlockPartition(const BlockGrid& grid, int nranks, std::vector<int> owner, Method method,
                 double seconds, std::vector<double> shares)
      : grid_(grid),
        nranks_(nranks),
        owner_(std::move(owner)),
        method_(method),
        partition_seconds_(seconds),
        shares_(std::move(shares)) {}

  BlockGrid grid_;
  int nranks_ = 1;
  std::vector<int> owner_;
  Method method_ = Method::single_rank;
  double partition_seconds_ = 0.0;
  std::vector<double> shares_;
};

template <typename Visit>
void BlockGrid::for_each_neighbour(int block, Visit&& visit) const {
  const auto [i, j, k] = cell(block);
  for (int dk = -1; dk <= 1; ++dk) {
    if (k + dk < 0 || k + dk >= dims[2]) continue;
    for (int dj = -1; dj <= 1; ++dj) {
      if (j + dj < 0 || j + dj >= dims[1]) continue;
      for (int di = -1; di <= 1; ++di) {
        if (i + di < 0 || i + di >= dims[0] || (di == 0 && dj == 0 && dk == 0)) continue;
        visit(index(i + di, j + dj, k + dk));
      }
    }
  }
}

}  // namespace dem::par
