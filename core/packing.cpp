#include "core/packing.hpp"

#include <cmath>
#include <unordered_map>

#include "core/counter_rng.hpp"

namespace dem::core {

double BoxRegion::volume() const {
  const Vec3 e = (hi - lo).cwiseMax(Vec3::Zero());
  return e.x() * e.y() * e.z();
}

bool CylinderBound::holds(const Vec3& x, double r) const {
  if (radius <= 0.0) return true;
  const Vec3 d = x - point;
  return (d - d.dot(axis) * axis).norm() <= radius - r;
}

std::vector<SphereSeed> lattice_packing(const LatticeSpec& s) {
  std::vector<SphereSeed> out;
  const double margin = s.radius + s.jitter;
  int n[3];
  for (int d = 0; d < 3; ++d) {
    const double room = s.region.hi[d] - s.region.lo[d] - 2.0 * margin;
    n[d] = room < 0.0 ? 0 : static_cast<int>(std::floor(room / s.spacing + 1e-9)) + 1;
  }
  std::uint64_t index = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i, ++index) {
        if (s.max_count >= 0 && static_cast<std::int64_t>(out.size()) >= s.max_count) return out;
        Vec3 x = s.region.lo + Vec3::Constant(margin) + s.spacing * Vec3(i, j, k);
        for (int d = 0; d < 3; ++d)
          x[d] += s.jitter * (2.0 * counter_uniform(s.seed, kPurposeJitter, index, d) - 1.0);
        if (s.inside.holds(x, s.radius)) out.push_back({x, s.radius});
      }
  return out;
}

std::vector<SphereSeed> random_packing(const RandomPackSpec& s) {
  std::vector<SphereSeed> out;
  const double h = 2.0 * s.radius_max;
  const Vec3 lo = s.region.lo;
  auto cell_key = [&](const Vec3& x) {
    const std::int64_t i = static_cast<std::int64_t>(std::floor((x[0] - lo[0]) / h));
    const std::int64_t j = static_cast<std::int64_t>(std::floor((x[1] - lo[1]) / h));
    const std::int64_t k = static_cast<std::int64_t>(std::floor((x[2] - lo[2]) / h));
    return (k * 1048576 + j) * 1048576 + i;
  };
  std::unordered_map<std::int64_t, std::vector<int>> cells;
  const std::int64_t attempts = s.max_attempts > 0 ? s.max_attempts : 200 * s.count + 1000;
  for (std::int64_t a = 0; a < attempts && static_cast<std::int64_t>(out.size()) < s.count; ++a) {
    const double r = s.radius_min + (s.radius_max - s.radius_min) *
                                        counter_uniform(s.seed, kPurposePacking, a, 3);
    Vec3 x;
    bool fits = true;
    for (int d = 0; d < 3; ++d) {
      const double room = s.region.hi[d] - s.region.lo[d] - 2.0 * r;
      if (room < 0.0) fits = false;
      x[d] = s.region.lo[d] + r + room * counter_uniform(s.seed, kPurposePacking, a, d);
    }
    if (!fits || !s.inside.holds(x, r)) continue;
    for (int dz = -1; dz <= 1 && fits; ++dz)
      for (int dy = -1; dy <= 1 && fits; ++dy)
        for (int dx = -1; dx <= 1 && fits; ++dx) {
          const auto it = cells.find(cell_key(x + h * Vec3(dx, dy, dz)));
          if (it == cells.end()) continue;
          for (const int o : it->second) {
            const double rr = r + out[o].r;
            if ((out[o].x - x).squaredNorm() < rr * rr) {
              fits = false;
              break;
            }
          }
        }
    if (!fits) continue;
    cells[cell_key(x)].push_back(static_cast<int>(out.size()));
    out.push_back({x, r});
  }
  return out;
}

}  // namespace dem::core
