#include "core/bond_list.hpp"

#include <algorithm>

namespace dem::core {

void sort_unique_bonds(std::vector<Bond>& bonds) {
  auto less = [](const Bond& a, const Bond& b) {
    return a.key1 != b.key1 ? a.key1 < b.key1 : a.key2 < b.key2;
  };
  auto same = [](const Bond& a, const Bond& b) { return a.key1 == b.key1 && a.key2 == b.key2; };
  std::sort(bonds.begin(), bonds.end(), less);
  bonds.erase(std::unique(bonds.begin(), bonds.end(), same), bonds.end());
}

void build_bond_list(BondList& list, const PebbleStore& pb, const PairList& pairs,
                     std::size_t n_owned_bodies, const std::vector<BondModel>& models,
                     FaultFlags& faults) {
  const std::vector<int>& by_key = pairs.key_order;
  auto find = [&](std::int64_t key) {
    const auto it = std::lower_bound(by_key.begin(), by_key.end(), key,
                                     [&](int i, std::int64_t k) { return pb.key[i] < k; });
    return it != by_key.end() && pb.key[*it] == key ? *it : -1;
  };
  auto owned = [&](int i) { return of_owned_body(pb, i, n_owned_bodies); };
  std::vector<Bond> kept;
  list.pebble1.clear();
  list.pebble2.clear();
  for (const Bond& b : list.bonds) {
    const int i = find(b.key1), j = find(b.key2);
    if (!owned(i) && !owned(j)) continue;
    if ((i < 0 || j < 0) && b.state == BondState::kBonded) {
      faults.raise("bond of pebbles ", b.key1 >> 16, ":", (b.key1 & 0xffff), " and ", b.key2 >> 16,
                   ":", (b.key2 & 0xffff), ": one pebble is not on this rank (the bond stretched "
                   "beyond the ghost reach; it should have broken: check the bond strengths)");
      continue;
    }  // a broken one is kept, its far pebble -1: a record that travels with its bodies
    kept.push_back(b);
    list.pebble1.push_back(i);
    list.pebble2.push_back(j);
  }
  list.bonds = std::move(kept);
  const std::size_t n = list.bonds.size();
  list.section.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    list.section[k] = list.pebble1[k] < 0 || list.pebble2[k] < 0
                          ? BondSection{}
                          : bond_section(models[list.bonds[k].model], pb.r[list.pebble1[k]],
                                         pb.r[list.pebble2[k]]);
  list.slot.assign(n, BondSlot{Vec3::Zero(), Vec3::Zero()});
  list.moment.assign(n, Vec3::Zero());
  list.body_first.assign(n_owned_bodies + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (owned(list.pebble1[k])) ++list.body_first[pb.body[list.pebble1[k]] + 1];
    if (owned(list.pebble2[k])) ++list.body_first[pb.body[list.pebble2[k]] + 1];
  }
  for (std::size_t b = 0; b < n_owned_bodies; ++b) list.body_first[b + 1] += list.body_first[b];
  list.entry.resize(list.body_first[n_owned_bodies]);
  std::vector<int> fill(list.body_first.begin(), list.body_first.end() - 1);
  for (std::size_t k = 0; k < n; ++k) {  // bond order: each body's entries come out sorted
    const int e = 2 * static_cast<int>(k);
    if (owned(list.pebble1[k])) list.entry[fill[pb.body[list.pebble1[k]]]++] = e;
    if (owned(list.pebble2[k])) list.entry[fill[pb.body[list.pebble2[k]]]++] = e + 1;
  }
}

}  // namespace dem::core
