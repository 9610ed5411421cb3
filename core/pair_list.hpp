// Pebble pairs within reach (Verlet list with skin), their contact histories and forces.
// Built at each rebuild from the cell grid. A pair (i, j) is stored once, oriented so that
// key(i) < key(j) (lower global id first), and only if at least one of the two bodies is owned:
// a pair spanning two ranks is computed on both from identical inputs (DESIGN.md "Determinism").
// Layout: CSR over pebbles i ("rows"), partners sorted by key; histories aligned to the pairs.
// Canonical order: pass 1 visits the rows in `row_order`, sorted by (Morton code of the position
// of the body's first pebble at the last rebuild on a lattice fixed in space, key), and adds each
// force into the
// two bodies' sums at once: the row's sum into side 1's body after the row, each pair's force
// into side 2's body as it comes. A body's sum therefore takes its terms in an order set by
// positions at the rebuild and keys only (every rank holds all pairs of its owned bodies), so it
// does not depend on array order or rank count; a restart orders by the checkpoint's rebuild
// positions and continues bit for bit.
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

// Contact frame of two touching pebbles (MODELS.md a.1): unit normal i -> j, overlap and the
// contact point in the middle of the overlap. Pass 1 and the contact output both use it: pass 1
// takes its normal and overlap and forms the levers from them (the point lies ri - overlap / 2
// along the normal from pebble i); the output writes the point.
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

// Sum of the pair forces on one body and of their moments about its centre.
struct BodySum {
  Vec3 force;
  Vec3 torque;
};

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
  // 0, or where `force` holds this step's force the contact's flags: ContactHistory::kTouching,
  // with kSlipping while it slides. Apart from the forces, so that a history takes 32 B.
  std::vector<unsigned char> touching;
  std::vector<Vec3> force;  // this step's force on side 2 (zero when not touching), for output
  std::vector<PairStiffness> stiffness;  // per pair, from the last rebuild
  std::vector<int> partner_body;         // body of each pair's partner, from the last rebuild
  std::vector<double> radius_sum;        // R1 + R2 of each pair, from the last rebuild
  std::vector<int> row_order;  // pebbles with at least one pair, in the canonical order
  // Per body (owned and ghost): this step's sum of pair forces and of their moments about the
  // body's centre, made by pass 1 in the canonical order (ghosts' sums are not used). Force and
  // moment side by side: pass 1 adds both into a scattered partner at once.
  std::vector<BodySum> body_sum;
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
// Morton code of a position on the lattice of 2^-12 m cells fixed in space (21 bits an axis,
// +-256 m about the origin; beyond it clamped, which keeps the order canonical).
std::uint64_t lattice_morton(const Vec3& x);
// Sorts the rows by (lattice_morton of x_rebuild at the first pebble of the row's body, key):
// x_rebuild holds every local pebble's position at the last rebuild (the current ones at a
// rebuild, the checkpoint's at a restart).
void order_rows(PairList& pairs, const PebbleStore& pebbles, const std::vector<Vec3>& x_rebuild);

}  // namespace dem::core
