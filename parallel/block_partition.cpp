#include "parallel/block_partition.hpp"

#include <metis.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.hpp"
#include "parallel/mpi_check.hpp"

static_assert(sizeof(idx_t) * 8 == DEM_METIS_IDX_WIDTH, "metis.h and the configure check disagree");

namespace dem::par {
namespace {

using core::InputError;
using core::str;

constexpr idx_t kMetisSeed = 20240601;  // fixed: the same graph gives the same parts every run
// Allowed imbalance 1.02 of the vertex weights. 1.05 let METIS stop at 3.5 % more bodies on one of
// two ranks of the weak-scaling bed (bench/RESULTS.md, 2026-12-24): the other rank waits that long
// each step. The price: cuts that bend through a dense bed, more ghosts on the busiest rank (up to
// 2.4x on the footing-like box, bench/comm/RESULTS_comm.md); 1.01 costs more for little better.
constexpr idx_t kMetisUfactor = 20;
constexpr std::int64_t kWorkWeight = 32;  // vertex weight per unit of work (an empty block: 1)
// METIS sums vertex weights in idx_t; larger totals are scaled down to this (still exact ints).
constexpr std::int64_t kMaxTotalVertexWeight = std::int64_t{1} << 28;
constexpr std::int64_t kMaxTotalEdgeWeight = std::int64_t{1} << 28;  // the same for edge weights
// Per-rank weights above this are refused, so the sum over ranks cannot overflow int64.
constexpr std::int64_t kMaxLocalWeight = std::int64_t{1} << 40;

std::vector<double> equal_shares(int nranks) {
  return std::vector<double>(std::size_t(nranks), 1.0 / nranks);
}

InputError too_many_ranks(int nranks, std::int64_t blocks, const char* where) {
  return InputError(str(nranks, " ranks but only ", blocks, " blocks", where,
                        ": use fewer ranks, a larger domain or a smaller minimum block edge"));
}

void check_grid(const BlockGrid& grid) {
  for (int d = 0; d < 3; ++d) {
    DEM_CHECK(grid.dims[d] >= 1, "block grid dims[", d, "] = ", grid.dims[d]);
    DEM_CHECK(grid.block_size[d] > 0.0, "block grid block_size[", d, "] = ", grid.block_size[d]);
  }
  const double blocks = double(grid.dims[0]) * grid.dims[1] * grid.dims[2];
  DEM_CHECK(blocks <= double(std::numeric_limits<int>::max() / 27), "too many blocks: ", blocks);
}

// Number of blocks along each axis for a block edge of at least h (double: no overflow).
std::array<double, 3> dims_for(const Vec3& extent, double h) {
  std::array<double, 3> n{};
  for (int d = 0; d < 3; ++d) n[d] = std::max(1.0, std::floor(extent[d] / h));
  return n;
}

double count_for(const Vec3& extent, double h) {
  const auto n = dims_for(extent, h);
  return n[0] * n[1] * n[2];
}

const char* metis_meaning(int rc) {
  switch (rc) {
    case METIS_ERROR_INPUT:
      return "METIS_ERROR_INPUT (erroneous inputs or options)";
    case METIS_ERROR_MEMORY:
      return "METIS_ERROR_MEMORY (insufficient memory)";
    case METIS_ERROR:
      return "METIS_ERROR (some other error)";
    default:
      return "an unknown METIS return code";
  }
}

// The block graph in METIS's CSR form: 26-neighbourhood, vertex and edge weights.
struct BlockGraph {
  std::vector<idx_t> xadj, adjncy, vwgt, adjwgt;
};

// An edge's weight in eighths of (work of its two blocks): what cutting it costs in ghosts. The
// bodies of one block within reach r of the other, for blocks of edge h and r = h / 2 (between the
// few-rank grids, r ~ h / 7, and the many-rank ones, r -> h): a face slab h^2 r, an edge's quarter
// cylinder pi r^2 h / 4 (0.39 of the slab), a corner's ball octant pi r^3 / 6 (0.13): 8 : 3 : 1.
constexpr std::int64_t kNeighbourEighths[4] = {0, 8, 3, 1};  // by the number of axes that differ

// Exactly w * budget / total where a total above the budget must be scaled (128-bit integers).
idx_t scaled_weight(__int128 w, __int128 total, __int128 budget) {
  return idx_t(total > budget ? w * budget / total : w);
}

BlockGraph block_graph(const BlockGrid& grid, std::span<const std::int64_t> weights) {
  const int n = grid.count();
  BlockGraph graph;
  graph.xadj.reserve(n + 1);
  graph.adjncy.reserve(std::size_t(n) * 26);
  graph.xadj.push_back(0);
  for (int b = 0; b < n; ++b) {
    grid.for_each_neighbour(b, [&](int other) { graph.adjncy.push_back(idx_t(other)); });
    graph.xadj.push_back(idx_t(graph.adjncy.size()));
  }
  // Vertex weight = kWorkWeight x work + 1: an empty block still counts (parts stay whole) but
  // weighs little, so thousands of empty blocks above a bed do not loosen the balance of the
  // work. Scaled (exactly) when the total is too big.
  __int128 total_work = 0;
  for (const std::int64_t w : weights) total_work += __int128(w) * kWorkWeight;
  const __int128 vertex_budget = kMaxTotalVertexWeight - n;
  graph.vwgt.resize(n);
  for (int b = 0; b < n; ++b)
    graph.vwgt[b] = scaled_weight(__int128(weights[b]) * kWorkWeight, total_work, vertex_budget) +
                    1;
  // Edge weight = 1 + the work next to the cut (kNeighbourEighths): METIS then minimizes the
  // ghosts a cut makes, not the faces it crosses. With weight 1 a cut through empty blocks above
  // a bed counted as much as one through the bed, and a tight balance bent the cut through the
  // bed (bench/comm/RESULTS_comm.md, 2026-12-24).
  std::vector<__int128> edge(graph.adjncy.size());
  __int128 total_edge = 0;
  for (int b = 0; b < n; ++b) {
    const auto cb = grid.cell(b);
    for (idx_t e = graph.xadj[b]; e < graph.xadj[b + 1]; ++e) {
      const int other = int(graph.adjncy[e]);
      const auto co = grid.cell(other);
      const int axes = (cb[0] != co[0]) + (cb[1] != co[1]) + (cb[2] != co[2]);
      edge[e] = (__int128(weights[b]) + weights[other]) * kNeighbourEighths[axes];
      total_edge += edge[e];
    }
  }
  graph.adjwgt.resize(edge.size());
  const __int128 edge_budget = kMaxTotalEdgeWeight - __int128(edge.size());
  for (std::size_t e = 0; e < edge.size(); ++e)
    graph.adjwgt[e] = scaled_weight(edge[e], total_edge, edge_budget) + 1;
  return graph;
}

struct MetisResult {
  int rc = METIS_OK;
  std::vector<int> part;
};

// shares: the target fraction of the work of each part (METIS's tpwgts; empty: equal parts).
MetisResult run_metis(BlockGraph& graph, int nparts, bool contiguous,
                      std::span<const double> shares) {
  idx_t options[METIS_NOPTIONS];
  const int rc_default = METIS_SetDefaultOptions(options);
  if (rc_default != METIS_OK)
    throw core::RuntimeFault(str("METIS_SetDefaultOptions returned ", metis_meaning(rc_default)));
  options[METIS_OPTION_NUMBERING] = 0;
  options[METIS_OPTION_SEED] = kMetisSeed;
  options[METIS_OPTION_UFACTOR] = kMetisUfactor;
  options[METIS_OPTION_CONTIG] = contiguous ? 1 : 0;

  idx_t nvtxs = idx_t(graph.vwgt.size()), ncon = 1, parts = nparts, objval = 0;
  std::vector<idx_t> part(graph.vwgt.size(), 0);
  std::vector<real_t> tpwgts(shares.begin(), shares.end());
  MetisResult result;
  result.rc = METIS_PartGraphKway(&nvtxs, &ncon, graph.xadj.data(), graph.adjncy.data(),
                                  graph.vwgt.data(), nullptr, graph.adjwgt.data(), &parts,
                                  tpwgts.empty() ? nullptr : tpwgts.data(), nullptr, options,
                                  &objval, part.data());
  if (result.rc != METIS_OK) return result;
  for (const idx_t p : part) DEM_CHECK(p >= 0 && p < nparts, "METIS returned part ", p);
  result.part.assign(part.begin(), part.end());
  return result;
}

// METIS may leave a part empty when there are few blocks per part. Each empty part takes one
// block of the largest part: the one with the fewest neighbours in its own part (its periphery,
// so the donor most likely stays connected), the lowest index on ties.
void fill_empty_parts(const BlockGrid& grid, int nparts, std::vector<int>& owner) {
  std::vector<int> blocks(nparts, 0);
  for (const int p : owner) ++blocks[p];
  for (int empty = 0; empty < nparts; ++empty) {
    if (blocks[empty] > 0) continue;
    const int donor = int(std::max_element(blocks.begin(), blocks.end()) - blocks.begin());
    DEM_CHECK(blocks[donor] >= 2, "no part can give a block to part ", empty);
    int best = -1, best_links = 27;
    for (int b = 0; b < int(owner.size()); ++b) {
      if (owner[b] != donor) continue;
      int links = 0;
      grid.for_each_neighbour(b, [&](int other) { links += owner[other] == donor; });
      if (links < best_links) {
        best = b;
        best_links = links;
      }
    }
    owner[best] = empty;
    --blocks[donor];
    ++blocks[empty];
  }
}

// Whether every part is one connected set of blocks in the 26-neighbourhood.
bool parts_are_connected(const BlockGrid& grid, int nparts, const std::vector<int>& owner) {
  std::vector<char> seen(owner.size(), 0), part_done(nparts, 0);
  std::vector<int> stack;
  for (int start = 0; start < int(owner.size()); ++start) {
    if (seen[start]) continue;
    const int part = owner[start];
    if (part_done[part]) return false;  // a second piece of a part already visited
    part_done[part] = 1;
    stack.assign(1, start);
    seen[start] = 1;
    while (!stack.empty()) {
      const int b = stack.back();
      stack.pop_back();
      grid.for_each_neighbour(b, [&](int other) {
        if (owner[other] == part && !seen[other]) {
          seen[other] = 1;
          stack.push_back(other);
        }
      });
    }
  }
  return true;
}

// Rank 0's share of partition(): contiguous parts, or plain k-way parts when METIS fails at
// contiguous ones; then no part left empty. The method says whether the parts are connected.
std::vector<int> partition_on_root(const BlockGrid& grid, std::span<const std::int64_t> weights,
                                   int nparts, std::span<const double> shares,
                                   BlockPartition::Method& method) {
  BlockGraph graph = block_graph(grid, weights);
  MetisResult result = run_metis(graph, nparts, true, shares);
  if (result.rc != METIS_OK) {
    const int rc_contiguous = result.rc;
    result = run_metis(graph, nparts, false, shares);
    if (result.rc != METIS_OK)
      throw core::RuntimeFault(str("METIS_PartGraphKway of ", grid.count(), " blocks into ", nparts,
                                   " parts returned ", metis_meaning(result.rc),
                                   " (with contiguous parts: ", metis_meaning(rc_contiguous), ")"));
  }
  fill_empty_parts(grid, nparts, result.part);
  method = parts_are_connected(grid, nparts, result.part) ? BlockPartition::Method::metis_contiguous
                                                          : BlockPartition::Method::metis;
  return std::move(result.part);
}

}  // namespace

int BlockGrid::block_of(const Vec3& x) const {
  std::array<int, 3> c{};
  for (int d = 0; d < 3; ++d) {
    const double t = (x[d] - lo[d]) / block_size[d];
    if (!(t >= 0.0))
      c[d] = 0;  // below the box, or NaN
    else if (t >= dims[d])
      c[d] = dims[d] - 1;
    else
      c[d] = std::min(static_cast<int>(t), dims[d] - 1);
  }
  return index(c[0], c[1], c[2]);
}

Vec3 BlockGrid::centre(int block) const {
  const auto c = cell(block);
  return lo + Vec3((c[0] + 0.5) * block_size[0], (c[1] + 0.5) * block_size[1],
                   (c[2] + 0.5) * block_size[2]);
}

BlockGrid make_block_grid(const BlockGridRequest& request) {
  const Vec3 extent = request.hi - request.lo;
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(request.lo[d]) || !std::isfinite(request.hi[d]) || !(extent[d] > 0.0))
      throw InputError(str("block grid: the box must have hi > lo on every axis, axis ", d,
                           " has lo = ", request.lo[d], ", hi = ", request.hi[d]));
  if (!(request.min_block_edge > 0.0) || !std::isfinite(request.min_block_edge))
    throw InputError(
        str("block grid: minimum block edge must be > 0, got ", request.min_block_edge));
  if (request.nranks < 1 || request.blocks_per_rank < 1 || request.max_blocks < 1 ||
      request.max_blocks > kMaxBlocks)
    throw InputError(str("block grid: need nranks >= 1 (", request.nranks,
                         "), blocks_per_rank >= 1 (", request.blocks_per_rank,
                         ") and 1 <= max_blocks <= ", kMaxBlocks, " (", request.max_blocks, ")"));

  const double cap = request.max_blocks;
  const double target = std::min(double(request.blocks_per_rank) * request.nranks, cap);
  // count_for(h) falls as the edge h grows: the finest grid is at the minimum edge, the coarsest
  // (one block) at the largest extent. Bisect for the largest edge that still reaches target.
  double h = request.min_block_edge;
  if (count_for(extent, h) > target) {
    double fine = h, coarse = std::max(h, extent.maxCoeff());
    if (count_for(extent, coarse) >= target) {
      fine = coarse;
    } else {
      for (int iteration = 0; iteration < 200 && coarse - fine > 1e-15 * coarse; ++iteration) {
        const double mid = 0.5 * (fine + coarse);
        (count_for(extent, mid) >= target ? fine : coarse) = mid;
      }
    }
    h = count_for(extent, fine) <= cap ? fine : coarse;
  }
  const auto n = dims_for(extent, h);
  BlockGrid grid;
  grid.lo = request.lo;
  for (int d = 0; d < 3; ++d) {
    grid.dims[d] = static_cast<int>(n[d]);
    grid.block_size[d] = extent[d] / n[d];
  }
  return grid;
}

BlockPartition BlockPartition::partition(MPI_Comm comm, const BlockGrid& grid,
                                         std::span<const std::int64_t> local_weights,
                                         std::span<const double> shares) {
  int rank = 0, size = 1;
  check_mpi(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  check_mpi(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  check_grid(grid);
  const int nblocks = grid.count();
  if (size > nblocks) throw too_many_ranks(size, nblocks, "");
  std::vector<double> target = equal_shares(size);
  if (!shares.empty()) {
    // The same shares on every rank (the caller derives them from gathered values).
    DEM_CHECK(shares.size() == std::size_t(size), "partition: ", shares.size(), " shares for ",
              size, " ranks");
    double total = 0.0;
    for (const double f : shares) {
      DEM_CHECK(std::isfinite(f) && f > 0.0, "partition: a rank's share of the work is ", f);
      total += f;
    }
    for (int r = 0; r < size; ++r) target[r] = shares[r] / total;
  }

  // One rank's wrong weights would leave the others in the Allreduce: agree first.
  bool bad = local_weights.size() != std::size_t(nblocks);
  for (const std::int64_t w : local_weights) bad = bad || w < 0 || w > kMaxLocalWeight;
  int bad_local = bad ? 1 : 0, bad_any = 0;
  check_mpi(MPI_Allreduce(&bad_local, &bad_any, 1, MPI_INT, MPI_MAX, comm),
            "MPI_Allreduce(partition weights check)");
  if (bad_any != 0)
    throw core::InvariantError(str("BlockPartition::partition: every rank must give ", nblocks,
                                   " weights in [0, ", kMaxLocalWeight, "]; rank ", rank,
                                   bad ? " did not" : " did, another rank did not"));
  if (size == 1)
    return BlockPartition(grid, 1, std::vector<int>(nblocks, 0), Method::single_rank, 0, target);

  std::vector<std::int64_t> weights(nblocks);
  check_mpi(
      MPI_Allreduce(local_weights.data(), weights.data(), nblocks, MPI_INT64_T, MPI_SUM, comm),
      "MPI_Allreduce(partition weights)");

  // Rank 0 partitions; a failure there is broadcast so that every rank throws it.
  std::vector<int> owner(nblocks, 0);
  Method method = Method::metis_contiguous;
  std::string failure;
  double seconds = 0.0;
  if (rank == 0) {
    const auto start = std::chrono::steady_clock::now();
    try {
      owner = partition_on_root(grid, weights, size,
                                shares.empty() ? std::span<const double>{} : target, method);
    } catch (const std::exception& error) {
      failure = error.what();
      if (failure.empty()) failure = "METIS partition failed";
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::int64_t header[3] = {std::int64_t(failure.size()), std::int64_t(method),
                            std::bit_cast<std::int64_t>(seconds)};
  check_mpi(MPI_Bcast(header, 3, MPI_INT64_T, 0, comm), "MPI_Bcast(partition header)");
  if (header[0] > 0) {
    failure.resize(std::size_t(header[0]));
    check_mpi(MPI_Bcast(failure.data(), int(header[0]), MPI_CHAR, 0, comm),
              "MPI_Bcast(partition failure)");
    throw core::RuntimeFault(str("rank 0: ", failure));
  }
  check_mpi(MPI_Bcast(owner.data(), nblocks, MPI_INT, 0, comm), "MPI_Bcast(block owners)");
  return BlockPartition(grid, size, std::move(owner), Method(header[1]),
                        std::bit_cast<double>(header[2]), std::move(target));
}

BlockPartition BlockPartition::slabs(int nranks, const BlockGrid& grid, int axis) {
  check_grid(grid);
  DEM_CHECK(axis >= 0 && axis < 3, "slab axis ", axis);
  DEM_CHECK(nranks >= 1, "slab ranks ", nranks);
  const int layers = grid.dims[axis];
  if (nranks > layers) throw too_many_ranks(nranks, layers, str(" along axis ", axis).c_str());
  std::vector<int> owner(grid.count());
  for (int b = 0; b < grid.count(); ++b)
    owner[b] = static_cast<int>(std::int64_t(grid.cell(b)[axis]) * nranks / layers);
  return BlockPartition(grid, nranks, std::move(owner), Method::slabs, 0.0, equal_shares(nranks));
}

BlockPartition BlockPartition::bricks(int nranks, const BlockGrid& grid) {
  check_grid(grid);
  DEM_CHECK(nranks >= 1, "brick ranks ", nranks);
  // Cut area of a px x py x pz split of the box: (px - 1) * Ly * Lz + ...; least wins.
  const Vec3 len = grid.block_size.cwiseProduct(Vec3(grid.dims[0], grid.dims[1], grid.dims[2]));
  std::array<int, 3> best = {0, 0, 0};
  double best_area = std::numeric_limits<double>::infinity();
  for (int px = 1; px <= nranks; ++px) {
    if (nranks % px != 0 || px > grid.dims[0]) continue;
    for (int py = 1; py <= nranks / px; ++py) {
      if ((nranks / px) % py != 0 || py > grid.dims[1]) continue;
      const int pz = nranks / px / py;
      if (pz > grid.dims[2]) continue;
      const double area = (px - 1) * len[1] * len[2] + (py - 1) * len[0] * len[2] +
                          (pz - 1) * len[0] * len[1];
      if (area < best_area) best_area = area, best = {px, py, pz};
    }
  }
  if (best[0] == 0) throw too_many_ranks(nranks, grid.count(), " in a brick grid");
  std::vector<int> owner(grid.count());
  for (int b = 0; b < grid.count(); ++b) {
    const auto c = grid.cell(b);
    int brick[3];
    for (int d = 0; d < 3; ++d)
      brick[d] = static_cast<int>(std::int64_t(c[d]) * best[d] / grid.dims[d]);
    owner[b] = (brick[2] * best[1] + brick[1]) * best[0] + brick[0];
  }
  return BlockPartition(grid, nranks, std::move(owner), Method::bricks, 0.0, equal_shares(nranks));
}

std::int64_t BlockPartition::edge_cut() const {
  std::int64_t cut = 0;
  for (int b = 0; b < int(owner_.size()); ++b)
    grid_.for_each_neighbour(b, [&](int other) { cut += other > b && owner_[other] != owner_[b]; });
  return cut;
}

std::vector<int> BlockPartition::blocks_of(int rank) const {
  std::vector<int> blocks;
  for (int b = 0; b < int(owner_.size()); ++b)
    if (owner_[b] == rank) blocks.push_back(b);
  return blocks;
}

std::vector<int> BlockPartition::neighbour_ranks(int rank) const {
  std::vector<char> adjacent(nranks_, 0);
  for (int b = 0; b < int(owner_.size()); ++b) {
    if (owner_[b] != rank) continue;
    grid_.for_each_neighbour(b, [&](int other) {
      if (owner_[other] != rank) adjacent[owner_[other]] = 1;
    });
  }
  std::vector<int> ranks;
  for (int r = 0; r < nranks_; ++r)
    if (adjacent[r] != 0) ranks.push_back(r);
  return ranks;
}

std::vector<std::int64_t> BlockPartition::rank_weights(
    std::span<const std::int64_t> global_weights) const {
  DEM_CHECK(global_weights.size() == owner_.size(), "rank_weights: ", global_weights.size(),
            " weights for ", owner_.size(), " blocks");
  std::vector<std::int64_t> per_rank(nranks_, 0);
  for (std::size_t b = 0; b < owner_.size(); ++b) per_rank[owner_[b]] += global_weights[b];
  return per_rank;
}

double BlockPartition::imbalance(std::span<const std::int64_t> global_weights) const {
  const std::vector<std::int64_t> per_rank = rank_weights(global_weights);
  std::int64_t total = 0;
  for (const std::int64_t w : per_rank) total += w;
  if (total == 0) return 1.0;
  double worst = 0.0;  // the same operations on every rank, so the same bits
  for (int r = 0; r < nranks_; ++r)
    worst = std::max(worst, double(per_rank[r]) / (shares_[r] * double(total)));
  return worst;
}

}  // namespace dem::par
