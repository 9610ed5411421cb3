// Halo over MPI for a spatial decomposition into blocks (DESIGN.md "Parallel decomposition"):
// a rank owns the bodies whose centre lies in its blocks.
//   migrate():         bodies whose centre left the rank's blocks go to the new owner, with the
//                      histories of their contacts (whoever sends a body deletes it); the first
//                      call, when every rank holds the whole generated set, keeps only the owned.
//   exchange_ghosts(): a body within `reach` of a block of another rank is sent there as a ghost
//                      (new send lists); ghosts are appended after the owned bodies.
//   update_ghosts():   forward update of ghost pose and velocities along the same send lists.
// Terms as Cabana's Halo: "export" = owned bodies sent, "import" = ghosts received. Messages use
// a duplicated communicator and, between neighbours (the owners of adjacent blocks), a
// distributed-graph communicator: counts go first, then the data (MPI_Neighbor_alltoall(v)), so a
// rank talks to its few neighbours whatever the rank count. Only the migration right after a
// re-partition, when a body may go anywhere, is all-to-all.
#pragma once
#include <mpi.h>

#include <vector>

#include "core/interfaces.hpp"
#include "core/state.hpp"
#include "parallel/block_partition.hpp"
#include "parallel/block_work.hpp"

namespace dem::par {

// When a migration re-partitions the blocks (METIS, vertex weights = the modelled work per block,
// parallel/block_work.hpp). Two triggers, each decided from values every rank holds alike, so
// every rank decides the same:
//   work:    a rank's modelled work over its share of it (max over ranks) > work_threshold;
//   time:    over a window of at least time_window_seconds of work (mean over ranks), a rank's
//            work seconds (State::work_seconds: its own computation, no waits) over the mean >
//            time_threshold. The shares then move half-way (geometrically) toward each rank's
//            measured speed (modelled work per work second), so a slower core gets less; a work
//            rebalance keeps the shares. Costs the model misses it chases rather than balances:
//            shares cannot say which blocks cost more.
// A threshold <= 1 turns its trigger off. The partition never changes results (DESIGN.md
// "Determinism"), so a decision on timings costs reproducibility nothing.
struct RebalancePolicy {
  double work_threshold = 0.0;
  double time_threshold = 0.0;
  double time_window_seconds = 1.0;
  WorkModel work = WorkModel::measured();
};

class MpiHalo final : public core::Halo {
 public:
  // reach: the largest centre distance at which two bodies can interact before the next rebuild
  // (2 x largest bounding radius + skin).
  MpiHalo(MPI_Comm comm, BlockPartition partition, double reach, RebalancePolicy rebalance = {});
  ~MpiHalo() override;
  MpiHalo(const MpiHalo&) = delete;
  MpiHalo& operator=(const MpiHalo&) = delete;

  void migrate(core::State& state) override;
  void exchange_ghosts(core::State& state) override;
  void update_ghosts(core::State& state) override;

  const BlockPartition& partition() const { return partition_; }
  core::HaloStats stats() const override;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  BlockPartition partition_;
  bool rebalance_if_needed(const core::State& state);  // true when it re-partitioned
  // The time trigger: the new shares when it fires, else empty (collective when on).
  std::vector<double> shares_by_time(const core::State& state,
                                     std::span<const std::int64_t> rank_work);
  void build_neighbourhood();
  MPI_Comm graph_ = MPI_COMM_NULL;  // neighbours only
  std::vector<int> peers_;          // neighbour ranks, increasing

  double reach_;
  RebalancePolicy policy_;
  bool first_migration_ = true;
  std::int64_t rebalances_ = 0, time_rebalances_ = 0;
  double imbalance_before_ = 1.0, imbalance_after_ = 1.0;
  double window_start_ = 0.0;         // State::work_seconds when the time window began
  double last_work_imbalance_ = 1.0;  // max/mean work seconds over the last window measured
  std::vector<std::vector<int>> export_lists_;  // per rank: owned body indices sent as ghosts
  std::vector<int> import_counts_;              // per rank: ghosts received
  std::int64_t bytes_sent_ = 0, messages_sent_ = 0, ghosts_ = 0;
};

// How the first partition is made: METIS on the modelled work of the bodies and their pebbles
// (the default), or a fixed split ignoring the work: slabs along an axis (partition-independence
// tests), a brick grid (the baseline of bench/comm).
struct InitialSplit {
  enum class Kind { metis, slabs, bricks } kind = Kind::metis;
  int slab_axis = 2;
  WorkModel work = WorkModel::measured();
  static InitialSplit metis(WorkModel work = WorkModel::measured()) {
    return {Kind::metis, 2, work};
  }
  static InitialSplit slabs(int axis) { return {Kind::slabs, axis}; }
  static InitialSplit bricks() { return {Kind::bricks, 2}; }
};

// The block grid and the first partition for a state whose bodies every rank holds (just
// generated): the box is the bodies' bounding box grown by a margin, blocks at least `reach`
// wide, vertex weights the modelled work per block (no lists yet: bodies and pebbles). `later`:
// where bodies inserted later will be (the box covers them; they weigh nothing yet, a rebalance
// follows them).
BlockPartition initial_partition(MPI_Comm comm, const core::State& state, double reach,
                                 InitialSplit split = InitialSplit::metis(),
                                 const std::vector<core::Vec3>& later = {});
// 2 x largest body bounding radius + skin, the same on every rank.
double interaction_reach(const core::State& state, core::Collectives& collectives);

}  // namespace dem::par
