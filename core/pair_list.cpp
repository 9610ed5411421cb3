#include "core/pair_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>

#include "core/errors.hpp"

namespace dem::core {

// Pebbles larger than r_small form a class of their own: the cells are sized for the small ones,
// and the large ones search a wider cube of cells. Picked from a histogram of r / r_max by a cost
// model (cell visits plus candidate tests per pebble, at the bed's mean density); with one size,
// or where no split pays, r_small = r_max and every pebble uses the 27 cells around it.
double pair_search_small_radius(const PebbleStore& pb, double skin) {
  const std::size_t n = pb.size();
  if (n == 0 || pb.r_max <= 0.0) return pb.r_max;
  constexpr int kBins = 10;
  std::array<std::size_t, kBins + 1> count{};
  std::array<double, kBins + 1> largest{};
  Vec3 lo = pb.x[0], hi = pb.x[0];
  for (std::size_t i = 0; i < n; ++i) {
    const int k = std::min(kBins, static_cast<int>(kBins * pb.r[i] / pb.r_max));
    ++count[k];
    largest[k] = std::max(largest[k], pb.r[i]);
    lo = lo.cwiseMin(pb.x[i]);
    hi = hi.cwiseMax(pb.x[i]);
  }
  const double reach_max = 2.0 * pb.r_max + skin;
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(reach_max));
  const double density = static_cast<double>(n) / (extent.x() * extent.y() * extent.z());
  // Cost of one pebble that visits `cells` cells of edge h (a candidate test counts twice a visit).
  auto cost = [&](double cells, double h) { return cells * (1.0 + 2.0 * density * h * h * h); };
  double best_cost = static_cast<double>(n) * cost(14.0, reach_max), best_r = pb.r_max;
  std::size_t n_small = 0;
  double r_small = 0.0;
  for (int c = 0; c < kBins; ++c) {  // bins below c are small
    n_small += count[c];
    r_small = std::max(r_small, largest[c]);
    if (n_small == 0 || n_small == n) continue;
    const double h = 2.0 * r_small + skin;
    const double side = 2.0 * std::ceil(reach_max / h) + 1.0;
    const double total = static_cast<double>(n_small) * cost(14.0, h) +
                         static_cast<double>(n - n_small) * cost(side * side * side, h);
    if (total < best_cost) best_cost = total, best_r = r_small;
  }
  return best_r;
}

void build_pair_list(PairList& pairs, const PebbleStore& pb, double skin, CellGrid& grid) {
  const std::size_t n = pb.size();
  const double reach_max = 2.0 * pb.r_max + skin;
  const double r_small = pair_search_small_radius(pb, skin);
  grid.build(pb.x, n, 2.0 * r_small + skin, 4 * n + 64);
  const auto& dims = grid.dims();
  const auto& start = grid.start();
  const auto& items = grid.items();
  auto large = [&](int i) { return pb.r[i] > r_small; };
  // Small pebbles: each cell against itself and its 13 forward neighbours (half of the 26), so
  // every pair is tested once; the pair is then stored under its lower key. Large pebbles: the
  // cube of cells within reach of any partner, each large-large pair from its lower index. The
  // rows, sorted by the partner's key, are the list a full search per pebble gives.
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
  std::vector<int> large_pebbles;
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        const int cell = grid.index(x, y, z);
        for (int s = start[cell]; s < start[cell + 1]; ++s) {
          const int i = items[s];
          if (large(i)) {
            large_pebbles.push_back(i);
            continue;
          }
          for (int t = s + 1; t < start[cell + 1]; ++t)
            if (!large(items[t])) test(i, items[t]);
          for (const auto& o : kForward) {
            const int nx = x + o[0], ny = y + o[1], nz = z + o[2];
            if (nx < 0 || nx >= dims[0] || ny < 0 || ny >= dims[1] || nz >= dims[2]) continue;
            const int other = grid.index(nx, ny, nz);
            for (int t = start[other]; t < start[other + 1]; ++t)
              if (!large(items[t])) test(i, items[t]);
          }
        }
      }
  const int m = static_cast<int>(std::ceil(reach_max * grid.inv_cell_size() * (1.0 + 1e-12)));
  for (const int i : large_pebbles) {
    const auto c = grid.coords_of(pb.x[i]);
    for (int z = std::max(0, c[2] - m); z <= std::min(dims[2] - 1, c[2] + m); ++z)
      for (int y = std::max(0, c[1] - m); y <= std::min(dims[1] - 1, c[1] + m); ++y)
        for (int x = std::max(0, c[0] - m); x <= std::min(dims[0] - 1, c[0] + m); ++x) {
          const int cell = grid.index(x, y, z);
          for (int t = start[cell]; t < start[cell + 1]; ++t) {
            const int j = items[t];
            if (!large(j) || j > i) test(i, j);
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
  pairs.row_order.clear();  // order_rows makes it
  pairs.history.assign(pairs.partner.size(), ContactForces{});
  pairs.touching.assign(pairs.partner.size(), 0);
  pairs.force.assign(pairs.partner.size(), Vec3::Zero());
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
        saved.push_back({pb.key[i], pb.key[pairs.partner[p]], pairs.full_history(p)});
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
        const ContactHistory& h = saved[s++].h;
        pairs.history[p] = h;
        pairs.touching[p] = h.flags | ContactHistory::kTouching;
      }
    }
  }
}

namespace {

// Spreads the low 21 bits of v so that two zero bits follow each (Morton code helper).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::uint64_t lattice_morton(const Vec3& x) {
  // A fixed lattice, not one from the local bounding box: every rank, and a restart, find the
  // same code from the same bits. Finer than any pebble: Morton order is hierarchical, so the
  // order is the same coarse space-filling curve, and neighbours in space stay near in memory.
  constexpr double kCellsPerMetre = 4096.0;
  constexpr double kHalf = 1 << 20;
  std::uint64_t code = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = std::floor(x[a] * kCellsPerMetre) + kHalf;
    // Below the lattice, or NaN (!(c >= 0)), to its first cell; above it, to its last.
    const double clamped = !(c >= 0.0) ? 0.0 : std::min(c, 2.0 * kHalf - 1.0);
    code |= spread_bits(static_cast<std::uint64_t>(clamped)) << a;
  }
  return code;
}

void order_rows(PairList& pairs, const PebbleStore& pb, const std::vector<Vec3>& x_rebuild) {
  const std::size_t n = pb.size();
  if (x_rebuild.size() != n)
    throw InvariantError("order_rows: the rebuild positions do not match the pebbles");
  // A row takes its body's code, the code of the body's first pebble: a body's rows stay together,
  // in pebble order as in memory, and the bodies follow the curve as the owned ones lie in memory
  // (advance.cpp, sort_owned_bodies).
  std::vector<std::tuple<std::uint64_t, std::int64_t, int>> keyed;
  for (std::size_t i = 0; i < n; ++i)
    if (pairs.first[i] < pairs.first[i + 1])
      keyed.emplace_back(lattice_morton(x_rebuild[pb.body_first[pb.body[i]]]), pb.key[i],
                         static_cast<int>(i));
  std::sort(keyed.begin(), keyed.end());
  pairs.row_order.resize(keyed.size());
  for (std::size_t k = 0; k < keyed.size(); ++k) pairs.row_order[k] = std::get<2>(keyed[k]);
}

}  // namespace dem::core
