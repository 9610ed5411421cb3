// Mass properties of clump templates (MODELS.md c.1): volume, centroid and inertia tensor for
// unit density, and the principal frame a template's pebbles are stored in. A body of density rho
// and scale s made from them has mass rho s^3 V and inertia rho s^5 I. Units: those of the input
// (m -> m^3, m^5). Every function is a plain deterministic computation (fixed operation order, no
// threads, no random numbers): the same input gives the same bits.
//
// polyhedron_mass_properties (PFC `surfcalculate`): exact divergence-theorem sums over signed
// tetrahedra (reference point, a, b, c), reference = bounding-box centre to limit round-off.
//
// sphere_union_mass_properties (PFC `pebcalculate`): moments of the UNION of the pebbles, never the
// sum of pebble properties. Method (own choice, more accurate than a grid or PFC's cubes):
//  - a slice x = const of the union is a union of disks; its area moments (1, y, z, y^2, z^2, yz)
//    are exact by Green's theorem along the boundary arcs (arcs of each circle not inside another
//    disk), with closed-form integrals of cos^p sin^q;
//  - the slice moments are analytic in x except at breakpoints: pebble tips (x = c_x -+ r), the x
//    extremes of each pairwise intersection circle (two slice circles tangent) and the triple
//    points of three spheres (three slice circles through one point). Between two breakpoints a, b
//    the map x = a + (b - a) sin^2(pi t / 2) turns the (x - a)^(k/2) end behaviour into analytic
//    functions of t, integrated by adaptive 8-point Gauss-Legendre (an interval is bisected in t
//    until the rule on it and on its two halves agree within its share of the tolerance).
//  Convergence is exponential, where a 2D grid of columns or PFC's cube subdivision converge
//  algebraically (about h^1.5 and h) because of the cells cut by the surface: at the default
//  tolerance a sphere comes out to ~1e-12 (V) and ~1e-10 (I), a 30-pebble clump to ~1e-9, in
//  0.03-0.1 s. volume_error_bound is the sum over the accepted pieces of |coarse - fine| volume: a
//  conservative estimate (not a proof) of the error of the fine result returned. Pebbles inside
//  another pebble are dropped first. Cost: O(n^2) set-up, then (pieces ~ pairs + triples) x 24
//  slices x (active pebbles x their neighbours).
#pragma once
#include <span>
#include <string>

#include "core/tri_mesh.hpp"
#include "core/types.hpp"

namespace dem::core {

struct MassProperties {
  double volume = 0.0;
  Vec3 centroid = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();            // about the centroid, unit density, world axes
  Vec3 principal_moments = Vec3::Zero();  // ascending
  Mat3 principal_axes =
      Mat3::Identity();             // columns = unit eigenvectors, det = +1 (canonical signs)
  double volume_error_bound = 0.0;  // absolute (input units^3); 0 for the mesh
  std::string method;               // how V and I were obtained, for the case output
};

// Closed, outward-oriented mesh (is_closed). Throws InputError naming mesh.source_name if the mesh
// is not closed, if V <= 0 (e.g. inward normals) or if a principal moment is <= 0.
MassProperties polyhedron_mass_properties(const TriMesh& mesh);

// Union of the spheres (centres[i], radii[i]); stops when the estimated relative error of the
// volume and of the trace of the second moment is below relative_tolerance (in [1e-12, 0.1]).
// Throws InputError naming source_name for empty or mismatched spans, non-finite values,
// radii <= 0 or a tolerance out of range.
MassProperties sphere_union_mass_properties(std::span<const Vec3> centres,
                                            std::span<const double> radii,
                                            double relative_tolerance = 1e-4,
                                            const std::string& source_name = "pebble union");

// Principal frame: ascending moments, eigenvectors of Eigen::SelfAdjointEigenSolver with the
// largest-magnitude component of axes 0 and 1 made positive and axis 2 = axis 0 x axis 1. Fills
// principal_moments and principal_axes of mp from mp.inertia.
void set_principal_frame(MassProperties& mp);

// Expresses points (e.g. pebble centres) in the principal frame: p' = R^T (p - centroid),
// R = mp.principal_axes.
void to_principal_frame(const MassProperties& mp, std::span<Vec3> points);

}  // namespace dem::core
