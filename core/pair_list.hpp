// Pebble pairs within reach (Verlet list with skin), their contact histories and force slots.
// Built at each rebuild from the cell grid. A pair (i, j) is stored once, oriented so that
// key(i) < key(j) (lower global id first), and only if at least one of the two bodies is owned:
// a pair spanning two ranks is computed on both from identical inputs (DESIGN.md "Determinism").
// Layout: CSR over pebbles i, partners sorted by key; history and slots aligned to the pairs.
// Gather: each owned body has a list of its pair slots in canonical order (partner key, then own
// pebble key), so its force sum does not depend on array order or rank count.
// History lifetime: created on first touch, reset when the pebbles separate, carried across a
// rebuild by a merge-join on the pebble keys.
#pragma once
#include <cstdint>
#include <vector>

#include "core/cell_grid.hpp"
#include "core/linear_contact.hpp"
#include "core/pebble_store.hpp"

namespace dem::core {

struct KeyedHistory {
  std::int64_t key1, key2;
  ContactHistory h;
};

struct PairList {
  std::vector<int> first;     // pairs of pebble i: [first[i], first[i+1])
  std::vector<int> partner;   // pebble j of each pair
  std::vector<ContactHistory> history;
  std::vector<Vec3> slot_force;  // force on pebble j (side 2) of the current step
  std::vector<Vec3> slot_point;  // contact point of the current step
  std::vector<int> gather_first;  // per owned body: [gather_first[b], gather_first[b+1])
  std::vector<int> gather_pair;   // pair index p (body is side 2, +F) or ~p (side 1, -F)
  std::vector<int> key_order;     // pebble indices sorted by key

  std::size_t size() const { return partner.size(); }
};

// Builds pairs with centre distance < r_i + r_j + skin.
void build_pair_list(PairList& pairs, const PebbleStore& pebbles, double skin, CellGrid& grid);
// Touching histories sorted by (key1, key2), to survive a rebuild.
std::vector<KeyedHistory> save_histories(const PairList& pairs, const PebbleStore& pebbles);
// Restores saved histories onto the new pairs (merge-join on keys); pairs not found start fresh.
void restore_histories(PairList& pairs, const PebbleStore& pebbles,
                       const std::vector<KeyedHistory>& saved);
// Canonical gather lists of the owned bodies.
void build_gather_lists(PairList& pairs, const PebbleStore& pebbles, std::size_t n_owned_bodies);

}  // namespace dem::core
