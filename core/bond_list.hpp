// Parallel bonds between pebbles of different bodies (DESIGN.md "Data model": Bond).
// A bond is keyed by its two pebble keys (key1 < key2) and holds its model, state (bonded or the
// break mode) and incremental forces. A rank holds every bond one of whose bodies it owns, sorted
// by keys; a bond spanning two ranks is held and computed on both from identical inputs, and
// travels with a migrating body (Halo::migrate), so its history has the same bits on any rank
// count. Broken bonds stay in the list (carrying nothing) so that checkpoints and counts keep
// them; there is no healing. A broken bond's pebbles may drift apart beyond the ghost reach: its
// missing pebble then has index -1 (pebble1/pebble2), and only the rank owning the body of its
// first pebble counts and writes it.
// Per-step arrays (pebble indices, sections, slots, gather lists) are made at each rebuild.
// Gather: each owned body adds its bond slots in bond-key order (canonical).
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "core/errors.hpp"
#include "core/pair_list.hpp"
#include "core/parallel_bond.hpp"
#include "core/pebble_store.hpp"

namespace dem::core {

// Result of a bond's step: the force on pebble 2 and the contact point.
struct BondSlot {
  Vec3 force;
  Vec3 point;
};

struct Bond {
  std::int64_t key1, key2;  // pebble keys, key1 < key2
  int model;                // index into State::bond_models
  BondState state;
  BondHistory h;
};

// A bond failure, recorded by the rank that owns the body of key1.
struct BondBreak {
  double time;
  std::int64_t key1, key2;
  BondState mode;
  double sigma, tau;  // peripheral stresses at failure (Pa)
  Vec3 point;         // contact point
};

struct BondList {
  std::vector<Bond> bonds;  // sorted by (key1, key2)
  // Made at each rebuild, aligned to bonds:
  std::vector<int> pebble1, pebble2;
  std::vector<BondSection> section;
  std::vector<BondSlot> slot;   // force on pebble 2 and contact point of this step
  std::vector<Vec3> moment;     // pair moment on body 2 of this step
  // Gather: per owned body b, entries [body_first[b], body_first[b+1]) = 2 * bond + side
  // (side 0: the body holds pebble 1, side 1: pebble 2), in bond order.
  std::vector<int> body_first, entry;

  std::size_t size() const { return bonds.size(); }
};

// Whether a pebble (an index, or -1: a broken bond's pebble beyond the ghost reach) belongs to a
// body this rank owns. A bond is counted and written by the owner of its first pebble's body.
inline bool of_owned_body(const PebbleStore& pb, int pebble, std::size_t n_owned_bodies) {
  return pebble >= 0 && static_cast<std::size_t>(pb.body[pebble]) < n_owned_bodies;
}

// A new, stress-free bond between two pebbles (keys in either order).
inline Bond make_bond(std::int64_t key_a, std::int64_t key_b, int model) {
  return {std::min(key_a, key_b), std::max(key_a, key_b), model, BondState::kBonded, {}};
}

// Sorts by keys and drops duplicates (copies of one bond from two ranks are the same bits).
void sort_unique_bonds(std::vector<Bond>& bonds);
// Keeps the bonds with an owned body, finds their pebbles (pairs.key_order must be current) and
// makes the per-step arrays. A bond whose other pebble is absent (beyond the ghost reach) raises
// a fault.
void build_bond_list(BondList& list, const PebbleStore& pebbles, const PairList& pairs,
                     std::size_t n_owned_bodies, const std::vector<BondModel>& models,
                     FaultFlags& faults);
// Candidate bonds: pebble pairs of different bodies among pebbles [0, n) whose gap is at most
// gap_tolerance and that pass select(pebble i, pebble j). Keys ordered, sorted. Used at set-up,
// when every body is present.
template <typename Select>
std::vector<std::array<std::int64_t, 2>> touching_pebble_pairs(const PebbleStore& pebbles,
                                                               double gap_tolerance,
                                                               Select select) {
  PairList pl;
  CellGrid grid;
  build_pair_list(pl, pebbles, gap_tolerance, grid);
  std::vector<std::array<std::int64_t, 2>> out;
  for (std::size_t i = 0; i < pebbles.size(); ++i)
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p) {
      const int j = pl.partner[p];
      const double reach = pebbles.r[i] + pebbles.r[j] + gap_tolerance;
      if ((pebbles.x[j] - pebbles.x[i]).squaredNorm() <= reach * reach &&
          select(static_cast<int>(i), j))
        out.push_back({pebbles.key[i], pebbles.key[j]});
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace dem::core
