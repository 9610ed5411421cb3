// Seeded generator of angular, crushed-stone-like particle surfaces: closed, outward triangle
// soups to make Bubble Pack clump templates from (MODELS.md c.4). Gao & Meguid (2018, section 2)
// traced one crushed-limestone particle; this makes look-alikes of chosen elongation, flatness
// and angularity.
// Construction (all randomness from counter_rng keyed by (seed, kPurposeParticleShape, facet)):
//  1. icosphere: icosahedron subdivided `subdivisions` times, vertices on the unit sphere;
//  2. scaled to the ellipsoid of semi-axes 1, 1/elongation, 1/(elongation*flatness) (x, y, z);
//  3. `facets` cut planes: unit normal n uniform on the sphere, offset d = (1 - cut_depth u) h(n),
//     u uniform in (0, 1], h(n) = max_i x_i.n the support of the current vertices; every vertex
//     beyond the plane (x.n > d) moves along its ray from the centre onto it, x *= d / (x.n).
//     The cuts keep the topology, so the mesh stays closed, and put every vertex on the boundary
//     of the convex body (the ellipsoid cut by the planes). Moving along the ray, not along n,
//     keeps every tetrahedron (0, a, b, c) at positive volume: no triangle folds over or
//     collapses, whatever the cut (an orthogonal projection onto the plane flips triangles whose
//     normal faces away from n on elongated bodies);
//  3b. reflex edges are flipped until none is left (the icosphere's diagonals that cross a crease
//     between two facets dent it, up to 0.04 deep at level 3): still closed, same vertices, and
//     now convex, with flat facets;
//  4. moved to its centroid, rotated to its principal axes (second moments descending: x, y, z,
//     right-handed, largest component of each axis positive), stretched along them so that the
//     extents (max - min along each axis) have L/I = elongation and I/S = flatness exactly (the
//     cuts shorten the axes unevenly; a stretch along principal axes keeps them principal and
//     facets flat), and scaled to volume pi/6 (equivalent-sphere diameter 1; the case scales it).
// Same parameters, same bits (for a given binary and libm: the normals use std::cos/std::sin).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace dem::core {

// Stream of the shape generator (distinct from the kPurpose* of counter_rng.hpp).

struct AngularParticleParams {
  double elongation = 1.4;  // L/I >= 1 (longest over intermediate extent)
  double flatness = 1.3;    // I/S >= 1 (intermediate over shortest extent)
  int facets = 14;          // number of random cut planes (angularity), 0..1000
  double cut_depth = 0.25;  // plane offset (1 - cut_depth u) x support, in [0, 1)
  int subdivisions = 3;     // icosphere level, 0..7: 20 * 4^level triangles
  std::uint64_t seed = 1;
};

// Throws InputError naming the parameter, its value and the allowed range.
void validate(const AngularParticleParams& p);

// The particle surface (steps 1-4 above): 20 * 4^subdivisions triangles, outward winding,
// centroid at the origin, principal axes along x, y, z, volume pi/6.
std::vector<std::array<Vec3, 3>> angular_particle_soup(const AngularParticleParams& p);

// Icosphere of the given level (0..7) with its vertices on the sphere of that radius (> 0),
// outward winding, centred at the origin.
std::vector<std::array<Vec3, 3>> icosphere_soup(int subdivisions, double radius);

}  // namespace dem::core
