// Uniform cell grid over the bounding box of a point set, filled by counting sort.
// Used to find pebble pairs within reach (cells of the small pebbles' reach; larger pebbles search
// a wider cube of cells, core/pair_list.cpp) and to order bodies
// spatially for cache locality. The grid is rebuilt from scratch at each neighbour-list rebuild;
// its size is capped (a stray pebble far away enlarges the cells, never the memory).
#pragma once
#include <array>
#include <vector>

#include "core/types.hpp"

namespace dem::core {

class CellGrid {
 public:
  // cell_size: minimum edge length; max_cells: upper bound on the number of cells.
  void build(const std::vector<Vec3>& points, std::size_t n_points, double cell_size,
             std::size_t max_cells);
  int cell_of(const Vec3& p) const;
  std::array<int, 3> coords_of(const Vec3& p) const;
  int index(int ix, int iy, int iz) const { return (iz * dims_[1] + iy) * dims_[0] + ix; }
  const std::array<int, 3>& dims() const { return dims_; }
  double inv_cell_size() const { return inv_h_; }  // 1 / edge (the cap may have enlarged it)
  // Points in cell c: items()[start()[c] .. start()[c+1]).
  const std::vector<int>& start() const { return start_; }
  const std::vector<int>& items() const { return items_; }

 private:
  Vec3 lo_ = Vec3::Zero();
  double inv_h_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> start_, items_, cell_;
};

}  // namespace dem::core
