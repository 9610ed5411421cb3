// Pebbles: the contact unit (DESIGN.md "Data model"). World positions and radii of every pebble of
// every body (owned and ghost), in body order, so the pebbles of owned bodies come first.
// The layout (body, key, radius, material) is made at each neighbour-list rebuild; positions are
// regenerated from the bodies every step. Contact detection and the pair kernel see only pebbles;
// pebbles of the same body never interact.
#pragma once
#include <cstdint>
#include <vector>

#include "core/body_store.hpp"
#include "core/clump_template.hpp"

namespace dem::core {

// Canonical pebble key: (body gid, pebble index in its template). Orders pairs and gathers.
inline std::int64_t pebble_key(Gid gid, int local) { return (gid << 16) | local; }
inline constexpr int kMaxPebblesPerBody = 1 << 16;

struct PebbleStore {
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<int> body;           // index into BodyStore
  std::vector<std::int64_t> key;   // pebble_key
  std::vector<int> material;
  std::vector<int> body_first;     // pebbles of body b: [body_first[b], body_first[b+1])
  std::size_t n_owned = 0;         // pebbles of owned bodies
  double r_max = 0.0;              // largest pebble radius (owned and ghost)

  std::size_t size() const { return x.size(); }
};

void layout_pebbles(PebbleStore& pebbles, const BodyStore& bodies,
                    const std::vector<ClumpTemplate>& templates);
// Regenerates the world positions of the pebbles of bodies [first_body, last_body).
void update_pebble_positions(PebbleStore& pebbles, const BodyStore& bodies,
                             const std::vector<ClumpTemplate>& templates, std::size_t first_body,
                             std::size_t last_body);

}  // namespace dem::core
