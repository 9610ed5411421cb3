// Made-up contacts, bonds and wall triangles for the snapshot writer test: record `i` of a kind in
// snapshot `k` has values no two fields, records or snapshots share (and that use every bit of the
// mantissa), so a record written at the wrong offset, in the wrong field or truncated shows.
// Which rank gives which records: record_split, with ranks that give none.
#pragma once
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "io/snapshot_frame.hpp"

namespace dem::testing {

// The records a rank gives, from the number each rank gives; in descending order if `reversed`
// (the writer must keep the order given).
inline std::vector<int> record_block(int rank, const std::vector<int>& counts, bool reversed) {
  const int first = std::accumulate(counts.begin(), counts.begin() + rank, 0);
  std::vector<int> mine(static_cast<std::size_t>(counts[rank]));
  std::iota(mine.begin(), mine.end(), first);
  if (reversed) std::reverse(mine.begin(), mine.end());
  return mine;
}

// Records per rank: the given row for 1, 2 or 3 ranks, else blocks as even as they come.
inline std::vector<int> record_split(int size, int total, std::vector<std::vector<int>> rows) {
  if (size >= 1 && size <= 3) return rows[static_cast<std::size_t>(size - 1)];
  std::vector<int> counts;
  for (int r = 0; r < size; ++r) counts.push_back((r + 1) * total / size - r * total / size);
  return counts;
}

// Values of field `field` of the records, `per_record` each.
inline std::vector<double> test_values(int kind, int field, int per_record,
                                       const std::vector<int>& records, int k) {
  std::vector<double> out;
  for (const int i : records)
    for (int c = 0; c < per_record; ++c)
      out.push_back(1000.0 * kind + 100.0 * field + i + 0.001 * c + 0.1 * k + 1.0 / 3.0);
  return out;
}

template <typename T, typename Make>
std::vector<T> test_codes(const std::vector<int>& records, Make make) {
  std::vector<T> out;
  for (const int i : records) out.push_back(static_cast<T>(make(i)));
  return out;
}

struct ContactArrays {
  std::vector<double> ends, normal_force, shear_force, force, point;
  std::vector<std::int32_t> wall;
  ContactArrays(const std::vector<int>& ids, int k)
      : ends(test_values(1, 0, 6, ids, k)),
        normal_force(test_values(1, 1, 1, ids, k)),
        shear_force(test_values(1, 2, 1, ids, k)),
        force(test_values(1, 3, 3, ids, k)),
        point(test_values(1, 4, 3, ids, k)),
        wall(test_codes<std::int32_t>(ids, [k](int i) { return (i + k) % 4 - 1; })) {}
  io::ContactSnapshot view() const { return {ends, normal_force, shear_force, force, point, wall}; }
};

struct BondArrays {
  std::vector<double> ends, normal_force, axial_strain;
  std::vector<std::uint8_t> broken, state;
  BondArrays(const std::vector<int>& ids, int k)
      : ends(test_values(2, 0, 6, ids, k)),
        normal_force(test_values(2, 1, 1, ids, k)),
        axial_strain(test_values(2, 2, 1, ids, k)),
        broken(test_codes<std::uint8_t>(ids, [](int i) { return i % 3 == 0; })),
        state(test_codes<std::uint8_t>(ids, [](int i) { return i % 3 == 0 ? 1 + i % 2 : 3; })) {}
  io::BondSnapshot view() const { return {ends, normal_force, axial_strain, broken, state}; }
};

struct WallArrays {
  std::vector<double> corners, force;
  std::vector<std::int32_t> wall;
  WallArrays(const std::vector<int>& ids, int k)
      : corners(test_values(3, 0, 9, ids, k)),
        force(test_values(3, 2, 3, ids, k)),
        wall(test_codes<std::int32_t>(ids, [](int i) { return i / 2; })) {}
  io::WallSnapshot view() const { return {corners, wall, force}; }
};

}  // namespace dem::testing
