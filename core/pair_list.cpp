#include "core/pair_list.hpp"

#include <algorithm>
#include <numeric>

namespace dem::core {

void build_pair_list(PairList& pairs, const PebbleStore& pb, double skin, CellGrid& grid) {
  const std::size_t n = pb.size();
  const double reach_max = 2.0 * pb.r_max + skin;
  grid.build(pb.x, n, reach_max, 4 * n + 64);
  const auto& dims = grid.dims();
  const auto& start = grid.start();
  const auto& items = grid.items();
  // Each cell against itself and its 13 forward neighbours (half of the 26), so every pebble
  // pair is tested once; the pair is then stored under its lower key. The rows, sorted by the
  // partner's key, are the list a full 27-cell search per pebble gives.
  static constexpr int kForward[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},
                                          {-1, -1, 1}, {0, -1, 1}, {1, -1, 1}, {-1, 0, 1},
                                          {0, 0, 1},  {1, 0, 1},  {-1, 1, 1}, {0, 1, 1},
                                          {1, 1, 1}};
  std::vector<std::pair<int, int>> found;  // (lower key, higher key) pebble indices
  auto test = [&](int i, int j) {
    if (pb.body[j] == pb.body[i]) return;
    if (static_cast<std::size_t>(i) >= pb.n_owned && static_cast<std::size_t>(j) >= pb.n_owned)
      return;  // a pair is kept where at least one pebble is owned
    const double reach = pb.r[i] + pb.r[j] + skin;
    if ((pb.x[j] - pb.x[i]).squaredNorm() >= reach * reach) return;
    found.push_back(pb.key[i] < pb.key[j] ? std::pair{i, j} : std::pair{j, i});
  };
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        const int cell = grid.index(x, y, z);
        for (int s = start[cell]; s < start[cell + 1]; ++s) {
          const int i = items[s];
          for (int t = s + 1; t < start[cell + 1]; ++t) test(i, items[t]);
          for (const auto& o : kForward) {
            const int nx = x + o[0], ny = y + o[1], nz = z + o[2];
            if (nx < 0 || nx >= dims[0] || ny < 0 || ny >= dims[1] || nz >= dims[2]) continue;
            const int other = grid.index(nx, ny, nz);
            for (int t = start[other]; t < start[other + 1]; ++t) test(i, items[t]);
          }
        }
      }
  // CSR by the lower-key pebble, partners sorted by key.
  pairs.first.assign(n + 1, 0);
  for (const auto& [i, j] : found) ++pairs.first[i + 1];
  for (std::size_t i = 0; i < n; ++i) pairs.first[i + 1] += pairs.first[i];
  pairs.partner.resize(found.size());
  std::vector<int> fill(pairs.first.begin(), pairs.first.end() - 1);
  for (const auto& [i, j] : found) pairs.partner[fill[i]++] = j;
  for (std::size_t i = 0; i < n; ++i)
    std::sort(pairs.partner.begin() + pairs.first[i], pairs.partner.begin() + pairs.first[i + 1],
              [&](int a, int b) { return pb.key[a] < pb.key[b]; });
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
