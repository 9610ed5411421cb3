#include "core/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace dem::core {

void CellGrid::build(const std::vector<Vec3>& points, std::size_t n, double cell_size,
                     std::size_t max_cells) {
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  if (n > 0) {
    lo = hi = points[0];
    for (std::size_t i = 1; i < n; ++i) {
      lo = lo.cwiseMin(points[i]);
      hi = hi.cwiseMax(points[i]);
    }
  }
  double h = cell_size;
  const Vec3 extent = hi - lo;
  for (;;) {
    std::size_t cells = 1;
    for (int d = 0; d < 3; ++d) cells *= static_cast<std::size_t>(std::floor(extent[d] / h)) + 1;
    if (cells <= std::max<std::size_t>(max_cells, 1)) break;
    h *= 1.25;
  }
  lo_ = lo;
  inv_h_ = 1.0 / h;
  for (int d = 0; d < 3; ++d) dims_[d] = static_cast<int>(std::floor(extent[d] * inv_h_)) + 1;
  const std::size_t n_cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(n_cells + 1, 0);
  cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = cell_of(points[i]);
    ++start_[cell_[i] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) start_[c + 1] += start_[c];
  items_.resize(n);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) items_[fill[cell_[i]]++] = static_cast<int>(i);
}

std::array<int, 3> CellGrid::coords_of(const Vec3& p) const {
  std::array<int, 3> c;
  for (int d = 0; d < 3; ++d)
    c[d] = std::clamp(static_cast<int>(std::floor((p[d] - lo_[d]) * inv_h_)), 0, dims_[d] - 1);
  return c;
}

int CellGrid::cell_of(const Vec3& p) const {
  const auto c = coords_of(p);
  return index(c[0], c[1], c[2]);
}

}  // namespace dem::core
