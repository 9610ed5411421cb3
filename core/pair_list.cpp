#include "core/pair_list.hpp"

#include <algorithm>
#include <numeric>

namespace dem::core {

void build_pair_list(PairList& pairs, const PebbleStore& pb, double skin, CellGrid& grid) {
  const std::size_t n = pb.size();
  const double reach_max = 2.0 * pb.r_max + skin;
  grid.build(pb.x, n, reach_max, 4 * n + 64);
  pairs.first.assign(n + 1, 0);
  pairs.partner.clear();
  const auto& dims = grid.dims();
  const auto& start = grid.start();
  const auto& items = grid.items();
  std::vector<int> found;
  for (std::size_t i = 0; i < n; ++i) {
    pairs.first[i] = static_cast<int>(pairs.partner.size());
    const Vec3& xi = pb.x[i];
    const std::int64_t ki = pb.key[i];
    const bool owned_i = i < pb.n_owned;
    const auto c = grid.coords_of(xi);
    found.clear();
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= dims[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy;
        if (y < 0 || y >= dims[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx;
          if (x < 0 || x >= dims[0]) continue;
          const int cell = grid.index(x, y, z);
          for (int s = start[cell]; s < start[cell + 1]; ++s) {
            const int j = items[s];
            if (pb.key[j] <= ki || pb.body[j] == pb.body[i]) continue;
            if (!owned_i && static_cast<std::size_t>(j) >= pb.n_owned) continue;
            const double reach = pb.r[i] + pb.r[j] + skin;
            if ((pb.x[j] - xi).squaredNorm() < reach * reach) found.push_back(j);
          }
        }
      }
    }
    std::sort(found.begin(), found.end(), [&](int a, int b) { return pb.key[a] < pb.key[b]; });
    pairs.partner.insert(pairs.partner.end(), found.begin(), found.end());
  }
  pairs.first[n] = static_cast<int>(pairs.partner.size());
  pairs.history.assign(pairs.partner.size(), ContactHistory{});
  pairs.touching.assign(pairs.partner.size(), 0);
  pairs.slot.assign(pairs.partner.size(), PairSlot{Vec3::Zero(), Vec3::Zero()});
  pairs.key_order.resize(n);
  std::iota(pairs.key_order.begin(), pairs.key_order.end(), 0);
  std::sort(pairs.key_order.begin(), pairs.key_order.end(),
            [&](int a, int b) { return pb.key[a] < pb.key[b]; });
}

std::vector<KeyedHistory> save_histories(const PairList& pairs, const PebbleStore& pb) {
  std::vector<KeyedHistory> saved;
  for (const int i : pairs.key_order)  // key order of i, partners sorted: output is sorted
    for (int p = pairs.first[i]; p < pairs.first[i + 1]; ++p)
      if (pairs.touching[p])
        saved.push_back({pb.key[i], pb.key[pairs.partner[p]], pairs.history[p]});
  return saved;
}

void restore_histories(PairList& pairs, const PebbleStore& pb,
                       const std::vector<KeyedHistory>& saved) {
  std::size_t s = 0;
  for (const int i : pairs.key_order) {
    const std::int64_t ki = pb.key[i];
    while (s < saved.size() && saved[s].key1 < ki) ++s;
    for (int p = pairs.first[i]; p < pairs.first[i + 1] && s < saved.size(); ++p) {
      if (saved[s].key1 != ki) break;
      const std::int64_t kj = pb.key[pairs.partner[p]];
      while (s < saved.size() && saved[s].key1 == ki && saved[s].key2 < kj) ++s;
      if (s < saved.size() && saved[s].key1 == ki && saved[s].key2 == kj) {
        pairs.history[p] = saved[s++].h;
        pairs.touching[p] = 1;
      }
    }
  }
}

void build_gather_lists(PairList& pairs, const PebbleStore& pb, std::size_t n_owned_bodies) {
  std::vector<int>& first = pairs.gather_first;
  first.assign(n_owned_bodies + 1, 0);
  const std::size_t n = pb.size();
  for (std::size_t i = 0; i < n; ++i)
    for (int p = pairs.first[i]; p < pairs.first[i + 1]; ++p) {
      const std::size_t bj = pb.body[pairs.partner[p]];
      if (bj < n_owned_bodies) ++first[bj + 1];
    }
  for (std::size_t b = 0; b < n_owned_bodies; ++b) first[b + 1] += first[b];
  // Side-2 entries of body b, keyed by (partner key, own key).
  std::vector<std::pair<std::pair<std::int64_t, std::int64_t>, int>> keyed(first[n_owned_bodies]);
  std::vector<int> fill(first.begin(), first.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (int p = pairs.first[i]; p < pairs.first[i + 1]; ++p) {
      const int j = pairs.partner[p];
      const std::size_t bj = pb.body[j];
      if (bj < n_owned_bodies) keyed[fill[bj]++] = {{pb.key[i], pb.key[j]}, p};
    }
  pairs.gather_pair.resize(keyed.size());
  for (std::size_t b = 0; b < n_owned_bodies; ++b) {
    std::sort(keyed.begin() + first[b], keyed.begin() + first[b + 1]);
    for (int k = first[b]; k < first[b + 1]; ++k) pairs.gather_pair[k] = keyed[k].second;
  }
}

}  // namespace dem::core
