// Initial positions of spheres: a jittered cubic lattice, or a random packing without overlap
// (random sequential addition, accelerated by a cell grid) in a box region. Both are sequences
// of counter-based random numbers keyed by (seed, purpose, index): the same on every rank and
// for any rank count; every rank generates the whole set and keeps what it owns.
#pragma once
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace dem::core {

struct SphereSeed {
  Vec3 x;
  double r;
};

struct BoxRegion {
  Vec3 lo, hi;
  double volume() const;
};

// Keeps spheres wholly inside a cylinder (a triaxial specimen): distance from the axis <= R - r.
struct CylinderBound {
  Vec3 point = Vec3::Zero(), axis = Vec3::UnitZ();  // axis unit
  double radius = 0.0;                               // <= 0: no bound
  bool holds(const Vec3& x, double r) const;
};

struct LatticeSpec {
  BoxRegion region;
  CylinderBound inside;   // sites outside are skipped
  double radius = 0.0;
  double spacing = 0.0;   // centre distance (>= 2 radius)
  double jitter = 0.0;    // uniform +-jitter on each coordinate (m)
  std::int64_t max_count = -1;  // < 0: fill the region
  std::uint64_t seed = 1;
};

struct RandomPackSpec {
  BoxRegion region;
  CylinderBound inside;  // tries outside are rejected
  double radius_min = 0.0, radius_max = 0.0;  // uniform in [min, max]
  std::int64_t count = 0;                     // spheres wanted
  std::int64_t max_attempts = 0;              // <= 0: 200 * count
  std::uint64_t seed = 1;
};

std::vector<SphereSeed> lattice_packing(const LatticeSpec& spec);
// Fewer spheres than asked means the region is too small; the caller reports it.
std::vector<SphereSeed> random_packing(const RandomPackSpec& spec);

}  // namespace dem::core
