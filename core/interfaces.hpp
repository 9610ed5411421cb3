// The two interfaces through which core/ talks to other ranks (implemented in parallel/).
// Collectives: global reductions. Every quantity that feeds back into the dynamics or a decision
// (wall forces, unbalanced-force ratio, energies, max displacement, stop conditions) is reduced
// exactly (ExactSum limbs, max/min), so it has the same bits on any rank count.
// Halo: ownership and ghosts. migrate() moves bodies whose centre left this rank's region (with
// their histories); exchange_ghosts() builds new send lists and appends ghosts after the owned
// bodies; update_ghosts() refreshes ghost poses and velocities on the steps in between.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "core/errors.hpp"
#include "core/exact_sum.hpp"

namespace dem::core {

struct State;

class Collectives {
 public:
  virtual ~Collectives() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual bool any(bool local) = 0;
  virtual double max(double local) = 0;
  virtual double min(double local) = 0;
  virtual std::int64_t sum(std::int64_t local) = 0;
  virtual std::uint64_t sum_wrapping(std::uint64_t local) = 0;  // modulo 2^64 (hashes)
  virtual void sum_exact(std::span<ExactSum> sums) = 0;  // in place
  // Every rank's values, concatenated in rank order, on every rank (for small diagnostics).
  virtual std::vector<double> gather_all(std::span<const double> local) = 0;
  // Throws RuntimeFault on every rank if any rank raised a fault (message of the lowest rank).
  virtual void throw_if_any(const FaultFlags& faults) = 0;
};

// What the halo did, for summary.json and the benchmarks (this rank's counts).
struct HaloStats {
  std::int64_t bytes_sent = 0, messages_sent = 0;
  std::int64_t rebalances = 0;
  // Modelled work (parallel/block_work.hpp) over the rank's share of it, max over ranks
  // (max/mean for equal shares).
  double last_imbalance_before = 1.0, last_imbalance_after = 1.0;
  std::int64_t time_rebalances = 0;  // of the rebalances, those on measured time
  double last_work_imbalance = 1.0;  // max/mean work seconds over the last window measured
  double share = 1.0;                // this rank's share of the modelled work
  std::int64_t ghosts = 0;      // ghost bodies held now
  std::int64_t neighbours = 0;  // ranks exchanged with
  std::int64_t blocks = 0, edge_cut = 0;  // the partition: blocks, adjacent pairs split (global)
};

class Halo {
 public:
  virtual ~Halo() = default;
  virtual void migrate(State& state) = 0;
  virtual void exchange_ghosts(State& state) = 0;
  virtual void update_ghosts(State& state) = 0;
  virtual HaloStats stats() const { return {}; }
};

}  // namespace dem::core
