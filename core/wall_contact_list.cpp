#include "core/wall_contact_list.hpp"

#include <algorithm>
#include <array>

namespace dem::core {

void build_wall_contacts(WallContactList& list, const PebbleStore& pb, std::size_t n_owned_bodies,
                         const std::vector<Wall>& walls, double skin) {
  list.pebble.clear();
  list.wall.clear();
  list.tri.clear();
  list.tri_first.assign(1, 0);
  list.body_first.assign(n_owned_bodies + 1, 0);
  std::array<WallTouch, kMaxWallTouches> scratch;
  for (std::size_t b = 0; b < n_owned_bodies; ++b) {
    list.body_first[b] = static_cast<int>(list.pebble.size());
    for (int i = pb.body_first[b]; i < pb.body_first[b + 1]; ++i) {
      for (std::size_t w = 0; w < walls.size(); ++w) {
        const Wall& wall = walls[w];
        if (!wall.active) continue;
        if (wall.kind == WallKind::kMesh) {
          const auto tris = wall_candidate_triangles(wall, pb.x[i], pb.r[i] + skin);
          if (tris.empty()) continue;
          list.tri.insert(list.tri.end(), tris.begin(), tris.end());
        } else if (wall_touches(wall, {}, pb.x[i], pb.r[i], skin, scratch) == 0) {
          continue;
        }
        list.pebble.push_back(i);
        list.wall.push_back(static_cast<int>(w));
        list.tri_first.push_back(static_cast<int>(list.tri.size()));
      }
    }
  }
  list.body_first[n_owned_bodies] = static_cast<int>(list.pebble.size());
  const std::size_t n = list.pebble.size();
  list.n_touch.assign(n, 0);
  list.touch.assign(n * kMaxWallTouches, WallTouchState{});
  list.slot_force.assign(n * kMaxWallTouches, Vec3::Zero());
  list.slot_point.assign(n * kMaxWallTouches, Vec3::Zero());
}

std::vector<KeyedWallHistory> save_wall_histories(const WallContactList& list,
                                                  const PebbleStore& pb) {
  std::vector<KeyedWallHistory> saved;
  for (std::size_t e = 0; e < list.size(); ++e) {
    if (list.n_touch[e] == 0) continue;
    KeyedWallHistory k{pb.key[list.pebble[e]], list.wall[e], list.n_touch[e], {}};
    for (int t = 0; t < list.n_touch[e]; ++t) k.touch[t] = list.touch[e * kMaxWallTouches + t];
    saved.push_back(k);
  }
  return saved;
}

void restore_wall_histories(WallContactList& list, const PebbleStore& pb,
                            std::vector<KeyedWallHistory> saved) {
  auto less = [](const KeyedWallHistory& a, const KeyedWallHistory& b) {
    return a.pebble_key != b.pebble_key ? a.pebble_key < b.pebble_key : a.wall < b.wall;
  };
  std::sort(saved.begin(), saved.end(), less);
  for (std::size_t e = 0; e < list.size(); ++e) {
    KeyedWallHistory probe{pb.key[list.pebble[e]], list.wall[e], 0, {}};
    const auto it = std::lower_bound(saved.begin(), saved.end(), probe, less);
    if (it == saved.end() || it->pebble_key != probe.pebble_key || it->wall != probe.wall) continue;
    list.n_touch[e] = it->n_touch;
    for (int t = 0; t < it->n_touch; ++t) list.touch[e * kMaxWallTouches + t] = it->touch[t];
  }
}

}  // namespace dem::core
