// Bubble Pack: pebbles (overlapping spheres) filling a closed triangle mesh, for clump templates
// (MODELS.md c.4, reconstructed from PFC's documented behaviour of Taghavi 2011).
// Algorithm (step numbers of c.4):
//  1. Surface samples with inward normals: every mesh vertex (angle-weighted pseudo-normal) and
//     the centroids of a regular k x k split of every triangle (k = ceil(longest edge / spacing),
//     so a 12-triangle cube is sampled as densely as a fine mesh); no randomness.
//  2. Shrinking ball at each sample p with inward normal n: r = min over samples q with
//     t = (q - p).n > 0 of |q - p|^2 / (2 t), the largest ball tangent at p with no sample inside
//     (exact: a k-d tree query whose ball shrinks as candidates are found). r_max = max r.
//  3. Candidates with r < ratio * r_max are dropped.
//  4. Greedy acceptance by decreasing radius (ties by centre x, y, z): candidate s is rejected if
//     it lies inside an accepted pebble t (d + r_s <= r_t), or if for an overlapping t
//     (d < r_s + r_t) the valley angle psi = 180 deg - theta exceeds distance_deg, where
//     cos(theta) = (r_s^2 + r_t^2 - d^2) / (2 r_s r_t). Candidates overlapping nothing are kept.
//  5. Quality report (below).
// Sample spacing: by default ratio * r_max / 2 (c.4 step 1: edges <= ratio * r_max / 2), with
// r_max from a first pass at spacing r_eq / 8 (r_eq: equivalent-sphere radius of the mesh).
// Output order: acceptance order (decreasing radius, ties by position). Deterministic: the same
// mesh and parameters give the same bits.
// Units: those of the mesh (m).
#pragma once
#include <vector>

#include "core/tri_mesh.hpp"
#include "core/types.hpp"

namespace dem::core {

struct BubblePackParams {
  double distance_deg = 150.0;  // phi_d, in (0, 180): smoothness, more pebbles towards 180
  double ratio = 0.3;           // rho = r_min / r_max, in (0, 1)
  int max_pebbles = 0;          // 0 = no cap; else stop after that many pebbles
  double sample_spacing = 0.0;  // surface sample spacing (m); 0 = auto (see above)
  int volume_columns = 256;     // quality: columns across the union's box, 16..4096
};

struct BubblePackResult {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  double mesh_volume = 0.0;         // signed_volume(mesh) (exact for the closed mesh)
  double equivalent_radius = 0.0;   // r_eq = (3 V / (4 pi))^(1/3)
  double union_volume = 0.0;        // estimate_union_volume(centres, radii, volume_columns)
  double union_volume_ratio = 0.0;  // union_volume / mesh_volume
  // Over the quality samples (vertices plus the triangle split at half the sample spacing):
  // gap = distance from a mesh point outside the union to the union (exact), protrusion = depth
  // of a mesh point inside the union, max over pebbles of r - |x - c| (a lower bound of its
  // distance to the union boundary); deviation = max of the two.
  double max_surface_gap = 0.0;
  double max_protrusion = 0.0;
  double max_surface_deviation = 0.0;
  double max_surface_deviation_relative = 0.0;  // / equivalent_radius
  // Diagnostics.
  double r_max = 0.0;           // largest shrinking-ball radius
  double sample_spacing = 0.0;  // spacing used (m)
  int samples = 0;              // surface samples of the packing pass
  int candidates = 0;           // candidates left after the ratio filter
  int quality_samples = 0;
};

// Throws InputError naming mesh.source_name if the mesh is not closed or not outward
// (signed_volume <= 0), and naming the parameter if one is out of range.
BubblePackResult bubble_pack(const TriMesh& mesh, const BubblePackParams& p);

// Volume of a union of spheres: columns along z on a square grid of `columns` cells across the
// larger side of the union's x-y box, each column's union of z-intervals measured exactly (so
// only the x-y midpoint rule errs). Accuracy: relative error 2e-6 for one sphere at 256 columns,
// 2e-4 at 64 (tests/unit/test_bubble_pack.cpp). columns in [1, 65536].
double estimate_union_volume(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                             int columns);

}  // namespace dem::core
