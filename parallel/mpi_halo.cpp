#include "parallel/mpi_halo.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>
#include <type_traits>

#include "parallel/body_record.hpp"
#include "parallel/mpi_check.hpp"
#include "parallel/record_exchange.hpp"

namespace dem::par {

using core::Vec3;
using core::str;

namespace {

// The part of a ghost refreshed every step.
struct GhostState {
  double x[3], q[4], v[3], w[3];
};

double distance_to_block(const BlockGrid& g, int block, const Vec3& x) {
  const auto c = g.cell(block);
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = g.lo[k] + c[k] * g.block_size[k];
    const double hi = lo + g.block_size[k];
    // The grid's outer blocks extend to infinity (positions outside are clamped into them).
    const bool open_lo = c[k] == 0, open_hi = c[k] == g.dims[k] - 1;
    double e = 0.0;
    if (x[k] < lo && !open_lo) e = lo - x[k];
    if (x[k] > hi && !open_hi) e = x[k] - hi;
    d2 += e * e;
  }
  return std::sqrt(d2);
}

}  // namespace

MpiHalo::MpiHalo(MPI_Comm comm, BlockPartition partition, double reach, RebalancePolicy rebalance)
    : partition_(std::move(partition)), reach_(reach), policy_(rebalance) {
  check_mpi(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  check_mpi(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check_mpi(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
  const Vec3 bs = partition_.grid().block_size;
  DEM_CHECK(bs.minCoeff() >= reach_, "blocks must be at least one interaction reach wide");
  build_neighbourhood();
}

// Blocks are at least one reach wide, so ghosts only go to owners of adjacent blocks, and so do
// bodies between rebuilds (they move less than the skin): those ranks form the neighbourhood.
void MpiHalo::build_neighbourhood() {
  if (graph_ != MPI_COMM_NULL) MPI_Comm_free(&graph_);
  peers_ = partition_.neighbour_ranks(rank_);
  const int n = static_cast<int>(peers_.size());
  check_mpi(MPI_Dist_graph_create_adjacent(comm_, n, peers_.data(), MPI_UNWEIGHTED, n,
                                           peers_.data(), MPI_UNWEIGHTED, MPI_INFO_NULL,
                                           /*reorder=*/0, &graph_),
            "MPI_Dist_graph_create_adjacent");
}

MpiHalo::~MpiHalo() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && graph_ != MPI_COMM_NULL) MPI_Comm_free(&graph_);
  if (!finalized && comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

core::HaloStats MpiHalo::stats() const {
  core::HaloStats s{bytes_sent_, messages_sent_, rebalances_, imbalance_before_, imbalance_after_};
  s.time_rebalances = time_rebalances_;
  s.last_work_imbalance = last_work_imbalance_;
  s.share = rank_ < int(partition_.shares().size()) ? partition_.shares()[rank_] : 1.0;
  s.ghosts = ghosts_;
  s.neighbours = static_cast<std::int64_t>(peers_.size());
  s.blocks = partition_.grid().count();
  s.edge_cut = partition_.edge_cut();
  return s;
}

// The work per block is an exact integer and the work seconds are gathered, so every rank holds
// the same inputs and makes the same decision (RebalancePolicy).
bool MpiHalo::rebalance_if_needed(const core::State& s) {
  const bool by_work = policy_.work_threshold > 1.0, by_time = policy_.time_threshold > 1.0;
  if ((!by_work && !by_time) || first_migration_) return false;
  const BlockGrid& grid = partition_.grid();
  const std::vector<std::int64_t> weights = block_work(s, grid, policy_.work, s.bodies.n_owned);
  std::vector<std::int64_t> global(weights.size());
  check_mpi(MPI_Allreduce(weights.data(), global.data(), static_cast<int>(weights.size()),
                          MPI_INT64_T, MPI_SUM, comm_),
            "MPI_Allreduce(block weights)");
  const std::vector<std::int64_t> rank_work = partition_.rank_weights(global);
  const double before = partition_.imbalance(global);
  const std::vector<double> timed = by_time ? shares_by_time(s, rank_work) : std::vector<double>{};
  if (timed.empty() && !(by_work && before > policy_.work_threshold)) return false;
  partition_ = BlockPartition::partition(comm_, grid, weights,
                                         timed.empty() ? partition_.shares() : timed);
  build_neighbourhood();
  imbalance_before_ = before;
  imbalance_after_ = partition_.imbalance(global);
  ++rebalances_;
  if (!timed.empty()) ++time_rebalances_;
  return true;
}

std::vector<double> MpiHalo::shares_by_time(const core::State& s,
                                            std::span<const std::int64_t> rank_work) {
  const double mine = s.work_seconds - window_start_;
  std::vector<double> seconds(size_);
  check_mpi(MPI_Allgather(&mine, 1, MPI_DOUBLE, seconds.data(), 1, MPI_DOUBLE, comm_),
            "MPI_Allgather(work seconds)");
  double total = 0.0, slowest = 0.0;
  for (const double t : seconds) {
    total += t;
    slowest = std::max(slowest, t);
  }
  const double mean = total / size_;
  if (!(mean >= policy_.time_window_seconds)) return {};  // the window is still too short
  window_start_ = s.work_seconds;
  last_work_imbalance_ = slowest / mean;
  if (!(last_work_imbalance_ > policy_.time_threshold)) return {};
  // Speed = modelled work per work second. A rank with no work or no time has no measure and
  // gets the mean speed; speeds are kept within a factor 4 of the mean, so one odd window (a
  // rank descheduled on an oversubscribed node) cannot starve or flood a rank.
  std::vector<double> speed(size_, 0.0);
  double sum = 0.0;
  int measured = 0;
  for (int r = 0; r < size_; ++r)
    if (rank_work[r] > 0 && seconds[r] > 0.0) {
      speed[r] = double(rank_work[r]) / seconds[r];
      sum += speed[r];
      ++measured;
    }
  if (measured == 0) return {};
  const double mean_speed = sum / measured;
  double total_speed = 0.0;
  for (double& v : speed) {
    v = v > 0.0 ? std::clamp(v, 0.25 * mean_speed, 4.0 * mean_speed) : mean_speed;
    total_speed += v;
  }
  // Half a step (in the logarithm) from the present shares toward the measured ones: where the
  // model misses costs that vary in space, a rank given more work also gets work of another cost,
  // and the full step overshoots and flips back and forth.
  const std::vector<double>& now = partition_.shares();
  for (int r = 0; r < size_; ++r) speed[r] = std::sqrt(now[r] * speed[r] / total_speed);
  return speed;  // BlockPartition::partition normalises
}

void MpiHalo::migrate(core::State& s) {
  core::BodyStore& bd = s.bodies;
  bd.resize(bd.n_owned);  // ghosts are rebuilt by exchange_ghosts
  const bool repartitioned = rebalance_if_needed(s);
  std::vector<std::vector<BodyRecord>> out(size_);
  std::vector<core::Gid> leaving;
  std::vector<std::size_t> keep;
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const int dest = partition_.rank_of(bd.x[b]);
    if (dest == rank_) {
      keep.push_back(b);
    } else if (!first_migration_) {
      out[dest].push_back(pack_body(bd, b));
      leaving.push_back(bd.gid[b]);
    }
  }
  // Histories of the contacts of leaving bodies go with them (to the body's new owner).
  std::vector<std::vector<core::KeyedHistory>> hist_out(size_);
  std::vector<std::vector<core::KeyedWallHistory>> wall_out(size_);
  std::vector<std::vector<core::Bond>> bond_out(size_);
  if (!leaving.empty()) {
    std::vector<std::pair<core::Gid, int>> dest_of;
    for (int r = 0; r < size_; ++r)
      for (const BodyRecord& rec : out[r]) dest_of.push_back({rec.gid, r});
    std::sort(dest_of.begin(), dest_of.end());
    auto find = [&](core::Gid g) {
      const auto it = std::lower_bound(dest_of.begin(), dest_of.end(), std::pair{g, -1});
      return it != dest_of.end() && it->first == g ? it->second : -1;
    };
    for (const core::KeyedHistory& h : s.carried_histories) {
      const int r1 = find(h.key1 >> 16), r2 = find(h.key2 >> 16);
      if (r1 >= 0) hist_out[r1].push_back(h);
      if (r2 >= 0 && r2 != r1) hist_out[r2].push_back(h);
    }
    for (const core::KeyedWallHistory& h : s.carried_wall_histories)
      if (const int r = find(h.pebble_key >> 16); r >= 0) wall_out[r].push_back(h);
    for (const core::Bond& bond : s.bonds.bonds) {  // every bond of a leaving body goes with it
      const int r1 = find(bond.key1 >> 16), r2 = find(bond.key2 >> 16);
      if (r1 >= 0) bond_out[r1].push_back(bond);
      if (r2 >= 0 && r2 != r1) bond_out[r2].push_back(bond);
    }
  }
  first_migration_ = false;
  // A body goes to a neighbour unless the blocks were re-partitioned or it jumped further than a
  // block since the last rebuild (set by hand): then, decided together, all-to-all.
  // [0]: a body goes beyond the neighbours; [1]: a body is too large for the ghost reach (the
  // blocks were sized for the bodies planned at the start), found together so no rank waits.
  int local[2] = {repartitioned ? 1 : 0, 0}, any[2] = {0, 0};
  for (int r = 0; r < size_ && local[0] == 0; ++r)
    if ((!out[r].empty() || !hist_out[r].empty() || !wall_out[r].empty() ||
         !bond_out[r].empty()) &&
        !std::binary_search(peers_.begin(), peers_.end(), r))
      local[0] = 1;
  for (std::size_t b = 0; b < bd.n_owned; ++b)
    if (2.0 * bd.scale[b] * s.templates[bd.tmpl[b]].bounding_radius + s.skin > reach_ * (1 + 1e-12))
      local[1] = 1;
  check_mpi(MPI_Allreduce(local, any, 2, MPI_INT, MPI_MAX, comm_), "MPI_Allreduce(migration route)");
  if (any[1] != 0)
    throw core::InvariantError(str("a body's bounding radius outgrew the ghost reach ", reach_,
                                   " m the blocks were made for (rank ", rank_,
                                   local[1] ? " holds one)" : " holds none)"));
  const MPI_Comm graph = any[0] != 0 ? MPI_COMM_NULL : graph_;
  const auto in = exchange(comm_, graph, peers_, out, nullptr, &bytes_sent_, &messages_sent_);
  const auto hist_in = exchange(comm_, graph, peers_, hist_out, nullptr, &bytes_sent_, &messages_sent_);
  const auto wall_in = exchange(comm_, graph, peers_, wall_out, nullptr, &bytes_sent_, &messages_sent_);
  // Bond models are replicated: every rank takes the same branch of this collective.
  const auto bond_in = !s.bond_models.empty() ? exchange(comm_, graph, peers_, bond_out, nullptr, &bytes_sent_,
                                            &messages_sent_)
                                 : std::vector<core::Bond>{};
  std::vector<std::size_t> order = keep;
  bd.permute(order);  // keeps the staying bodies, in their order
  const std::size_t n_keep = bd.size();
  bd.resize(n_keep + in.size());
  for (std::size_t k = 0; k < in.size(); ++k) unpack_body(bd, n_keep + k, in[k]);
  bd.n_owned = bd.size();
  s.carried_histories.insert(s.carried_histories.end(), hist_in.begin(), hist_in.end());
  s.carried_wall_histories.insert(s.carried_wall_histories.end(), wall_in.begin(), wall_in.end());
  s.bonds.bonds.insert(s.bonds.bonds.end(), bond_in.begin(), bond_in.end());
}

void MpiHalo::exchange_ghosts(core::State& s) {
  core::BodyStore& bd = s.bodies;
  const BlockGrid& grid = partition_.grid();
  export_lists_.assign(size_, {});
  std::vector<std::vector<BodyRecord>> out(size_);
  std::vector<int> seen(size_, -1);
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const int home = grid.block_of(bd.x[b]);
    auto consider = [&](int block) {
      const int r = partition_.owner()[block];
      if (r == rank_ || seen[r] == static_cast<int>(b)) return;
      if (distance_to_block(grid, block, bd.x[b]) >= reach_) return;
      seen[r] = static_cast<int>(b);
      export_lists_[r].push_back(static_cast<int>(b));
      out[r].push_back(pack_body(bd, b));
    };
    consider(home);
    grid.for_each_neighbour(home, consider);
  }
  const auto in = exchange(comm_, graph_, peers_, out, &import_counts_, &bytes_sent_, &messages_sent_);
  const std::size_t n_owned = bd.n_owned;
  bd.resize(n_owned + in.size());
  for (std::size_t k = 0; k < in.size(); ++k) unpack_body(bd, n_owned + k, in[k]);
  bd.n_owned = n_owned;
  ghosts_ = static_cast<std::int64_t>(in.size());
}

void MpiHalo::update_ghosts(core::State& s) {
  core::BodyStore& bd = s.bodies;
  std::vector<std::vector<GhostState>> out(size_);
  for (int r = 0; r < size_; ++r) {
    out[r].reserve(export_lists_[r].size());
    for (const int b : export_lists_[r]) {
      GhostState g;
      for (int c = 0; c < 3; ++c) g.x[c] = bd.x[b][c], g.v[c] = bd.v[b][c], g.w[c] = bd.w[b][c];
      g.q[0] = bd.q[b].w(), g.q[1] = bd.q[b].x(), g.q[2] = bd.q[b].y(), g.q[3] = bd.q[b].z();
      out[r].push_back(g);
    }
  }
  const auto in = exchange(comm_, graph_, peers_, out, nullptr, &bytes_sent_, &messages_sent_,
                           &import_counts_);
  DEM_CHECK(in.size() == bd.n_ghost(), "ghost update of ", in.size(), " bodies for ",
            bd.n_ghost(), " ghosts");
  for (std::size_t k = 0; k < in.size(); ++k) {
    const std::size_t i = bd.n_owned + k;
    const GhostState& g = in[k];
    bd.x[i] = Vec3(g.x[0], g.x[1], g.x[2]);
    bd.v[i] = Vec3(g.v[0], g.v[1], g.v[2]);
    bd.w[i] = Vec3(g.w[0], g.w[1], g.w[2]);
    bd.q[i] = core::Quat(g.q[0], g.q[1], g.q[2], g.q[3]);
  }
}

double interaction_reach(const core::State& s, core::Collectives& col) {
  double r_max = 0.0;
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    r_max = std::max(r_max, s.bodies.scale[b] * s.templates[s.bodies.tmpl[b]].bounding_radius);
  return 2.0 * col.max(r_max) + s.skin;
}

BlockPartition initial_partition(MPI_Comm comm, const core::State& s, double reach,
                                 InitialSplit split, const std::vector<Vec3>& later) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(1.0);
  if (s.bodies.size() > 0) {
    lo = hi = s.bodies.x[0];
    for (const Vec3& x : s.bodies.x) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  } else if (!later.empty()) {
    lo = hi = later[0];
  }
  for (const Vec3& x : later) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  const Vec3 margin = Vec3::Constant(reach);
  BlockGridRequest request{lo - margin, hi + margin, reach, size};
  const BlockGrid grid = make_block_grid(request);
  if (split.kind == InitialSplit::Kind::slabs)
    return BlockPartition::slabs(size, grid, split.slab_axis);
  if (split.kind == InitialSplit::Kind::bricks) return BlockPartition::bricks(size, grid);
  // Every rank holds all bodies: count them once.
  const std::vector<std::int64_t> weights =
      block_work(s, grid, split.work, rank == 0 ? s.bodies.size() : 0);
  return BlockPartition::partition(comm, grid, weights);
}

}  // namespace dem::par
