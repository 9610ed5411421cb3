#include "parallel/block_work.hpp"

namespace dem::par {

std::vector<std::int64_t> block_work(const core::State& s, const BlockGrid& grid,
                                     const WorkModel& model, std::size_t n_bodies) {
  std::vector<std::int64_t> work(grid.count(), 0);
  const core::BodyStore& bd = s.bodies;
  std::vector<int> body_block(n_bodies);  // of each counted body, found once
  for (std::size_t b = 0; b < n_bodies; ++b) {
    body_block[b] = grid.block_of(bd.x[b]);
    work[body_block[b]] +=
        model.body + model.pebble * static_cast<std::int64_t>(s.templates[bd.tmpl[b]].size());
  }
  const core::PebbleStore& pb = s.pebbles;
  const std::size_t n_pebbles = pb.size();
  if (pb.body.size() != n_pebbles) return work;
  // The block of the first of two pebbles whose body this rank holds among [0, n_bodies), or -1.
  auto block_of_pair = [&](int i, int j) {
    for (const int p : {i, j})
      if (p >= 0 && static_cast<std::size_t>(p) < n_pebbles &&
          static_cast<std::size_t>(pb.body[p]) < n_bodies)
        return body_block[pb.body[p]];
    return -1;
  };
  const core::PairList& pairs = s.pairs;
  if (model.pair != 0 && pairs.first.size() == n_pebbles + 1)
    for (std::size_t i = 0; i < n_pebbles; ++i)
      for (int p = pairs.first[i]; p < pairs.first[i + 1]; ++p)
        if (const int block = block_of_pair(int(i), pairs.partner[p]); block >= 0)
          work[block] += model.pair;
  const core::BondList& bonds = s.bonds;
  if (model.bond != 0 && bonds.pebble1.size() == bonds.size() && bonds.pebble2.size() == bonds.size())
    for (std::size_t k = 0; k < bonds.size(); ++k)
      if (bonds.bonds[k].state == core::BondState::kBonded)
        if (const int block = block_of_pair(bonds.pebble1[k], bonds.pebble2[k]); block >= 0)
          work[block] += model.bond;
  return work;
}

}  // namespace dem::par
