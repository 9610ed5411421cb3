// Pebble pairs within reach (Verlet list with skin), their contact histories and force slots.
// Built at each rebuild from the cell grid. A pair (i, j) is stored once, oriented so that
// key(i) < key(j) (lower global id first), and only if at least one of the two bodies is owned:
// a pair spanning two ranks is computed on both from identical inputs (DESIGN.md "Determinism").
// Layout: CSR over pebbles i, partners sorted by key; history and slots aligned to the pairs.
// Gather: each owned body sums, in a canonical order that depends only on keys, first the pairs
// in which one of its pebbles is side 1 (pebble by pebble, partners by key: the CSR order; summed
// already in pass 1), then the pairs in which it is side 2 (its gather list, sorted by (partner
// key, own key)). So its force sum does not depend on array order or rank count.
// Pass 1 also forms the moment of the side-2 force, so the gather only adds.
// History lifetime: created on first touch, reset when the pebbles separate, carried across a
// rebuild by a merge-join on the pebble keys.
#pragma once
#include <cmath>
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

// Result of pass 1 for one pair: the force on side 2 and its moment about side 2's body centre.
struct PairSlot {
  Vec3 force;
  Vec3 torque;
};

// Contact frame of two touching pebbles (MODELS.md a.1): unit normal i -> j, overlap and the
// contact point in the middle of the overlap. Pass 1 and the contact output both use it, so the
// point written out has the bits pass 1 used.
struct PairContact {
  Vec3 normal;
  double overlap;
  Vec3 point;
};
inline PairContact pair_contact(const Vec3& xi, double ri, const Vec3& d, double rsum, double dist) {
  const Vec3 nrm = d * (1.0 / dist);
  const double overlap = rsum - dist;
  return {nrm, overlap, xi + (ri - 0.5 * overlap) * nrm};
}
inline PairContact pair_contact(const Vec3& xi, double ri, const Vec3& xj, double rj) {
  const Vec3 d = xj - xi;
  return pair_contact(xi, ri, d, ri + rj, std::sqrt(d.squaredNorm()));
}

// Contact constants of one pair from radii, masses and E* (eqs 1-4): kn and the dashpots'
// critical coefficient 2 sqrt(m_c kn). Formed at each rebuild (update_pair_constants); every
// change of radii, masses or laws (stage start, clump replacement, mass scaling) forces one.
struct PairStiffness {
  double kn;
  double c_crit;
};

struct PairList {
  std::vector<int> first;     // pairs of pebble i: [first[i], first[i+1])
  std::vector<int> partner;   // pebble j of each pair
  std::vector<ContactForces> history;
  // 0, or where the slot holds this step's force the contact's flags: ContactHistory::kTouching,
  // with kSlipping while it slides. Apart from the forces, so that a history takes 32 B.
  std::vector<unsigned char> touching;
  std::vector<PairSlot> slot;
  std::vector<PairStiffness> stiffness;  // per pair, from the last rebuild
  std::vector<int> partner_body;         // body of each pair's partner, from the last rebuild
  std::vector<double> radius_sum;        // R1 + R2 of each pair, from the last rebuild
  // Per pebble: sum of -F and of its moment over the pairs where the pebble is side 1, made by
  // pass 1 in CSR order (the canonical side-1 order), so the gather reads it instead of the slots.
  // Zero at the rebuild; pass 1 renews only the pebbles with pairs (side1_pebbles): clump
  // pebbles inside their clump have none.
  std::vector<Vec3> side1_force, side1_torque;
  std::vector<int> side1_pebbles;  // pebbles that are side 1 of at least one pair, ascending
  std::vector<int> gather_first;  // per owned body: [gather_first[b], gather_first[b+1])
  std::vector<int> gather_pair;   // pairs in which the body is side 2, canonical order
  std::vector<int> key_order;     // pebble indices sorted by key

  std::size_t size() const { return partner.size(); }
  // Pair p's history with its flags, as checkpoints and migration carry it.
  ContactHistory full_history(std::size_t p) const { return {{history[p]}, touching[p]}; }
};

// Radius below which (inclusive) pebbles are searched on cells of 2 r_small + skin; larger ones
// search a wider cube of those cells. r_max where one cell size serves all (one size of pebble).
double pair_search_small_radius(const PebbleStore& pebbles, double skin);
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
