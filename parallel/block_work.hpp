// The modelled work of each block, the vertex weight a re-partition balances (parallel/
// block_partition.hpp), with the item costs of core/work_model.hpp:
//   work(block) = body x owned bodies + pebble x their pebbles
//               + pair x candidate pairs + bond x bonds (each held pair or bond counted once, at
//                 the block of its first owned side).
// The counts are exact integers read from the state, so every run decides alike; like LAMMPS's
// `balance weight neigh`, the weights need no timing and cost reproducibility nothing (a
// partition never changes results, DESIGN.md "Determinism"). Pairs and bonds are counted from the
// lists of the last rebuild while they still match the pebble store (before a migration moves
// bodies); without lists (the first partition) only bodies and pebbles count.
#pragma once
#include <cstdint>
#include <vector>

#include "core/state.hpp"
#include "core/work_model.hpp"
#include "parallel/block_partition.hpp"

namespace dem::par {

using core::WorkModel;

// This rank's modelled work per block of grid over its bodies [0, n_bodies) (all bodies when
// every rank holds the whole set: count on one rank only).
std::vector<std::int64_t> block_work(const core::State& state, const BlockGrid& grid,
                                     const WorkModel& model, std::size_t n_bodies);

}  // namespace dem::par
