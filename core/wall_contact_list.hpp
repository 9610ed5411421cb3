// Pebble-wall contact candidates, their histories and force slots.
// One entry per (owned pebble, wall) within reach at the last rebuild, grouped by owned body in
// body order and by wall index inside a body: that is the canonical gather order. A mesh entry
// keeps its candidate triangles. An entry holds up to kMaxWallTouches touches (a pebble in a mesh
// corner touches several faces); a touch keeps its shear history from one step to the next by
// matching the nearest previous normal, so a pebble rolling across the shared edge of two
// triangles keeps its history (no bump). Entries are made only for owned pebbles: a pebble-wall
// contact is computed by the owner of the pebble alone. Histories survive a rebuild by a
// merge-join on (pebble key, wall index).
#pragma once
#include <cstdint>
#include <vector>

#include "core/linear_contact.hpp"
#include "core/pebble_store.hpp"
#include "core/walls.hpp"

namespace dem::core {

inline constexpr int kMaxWallTouches = 4;

struct WallTouchState {
  ContactHistory h;
  Vec3 normal = Vec3::Zero();
};

struct WallContactList {
  std::vector<int> pebble, wall;
  std::vector<int> body_first;  // per owned body: entries [body_first[b], body_first[b+1])
  std::vector<int> tri_first, tri;  // mesh candidate triangles per entry (CSR)
  std::vector<unsigned char> n_touch;
  std::vector<WallTouchState> touch;  // entry * kMaxWallTouches + k
  std::vector<Vec3> slot_force;       // force on the pebble, same indexing
  std::vector<Vec3> slot_point;

  std::size_t size() const { return pebble.size(); }
};

struct KeyedWallHistory {
  std::int64_t pebble_key;
  int wall;
  unsigned char n_touch;
  WallTouchState touch[kMaxWallTouches];
};

void build_wall_contacts(WallContactList& list, const PebbleStore& pebbles,
                         std::size_t n_owned_bodies, const std::vector<Wall>& walls, double skin);
std::vector<KeyedWallHistory> save_wall_histories(const WallContactList& list,
                                                  const PebbleStore& pebbles);
void restore_wall_histories(WallContactList& list, const PebbleStore& pebbles,
                            std::vector<KeyedWallHistory> saved);

}  // namespace dem::core
