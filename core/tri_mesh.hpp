// Triangle-mesh wall geometry: a rigid, bounded, two-sided surface (e.g. from an STL file) and
// the sphere-mesh contact query used by the wall kernel.
// Building: build_tri_mesh welds the triangle soup (vertices closer than a tolerance relative to
// the bounding-box diagonal become one), builds the edge table and the vertex -> triangle table,
// and rejects bad input (no triangles, non-finite or degenerate triangles) with an InputError
// naming the source and the 1-based triangle index; nothing is dropped silently.
// Ownership: a TriMesh is a plain value, replicated on every rank with its wall. It moves by
// translate(), which shifts the vertices and the box in place (normals and topology unchanged);
// for long runs keep the reference mesh and translate a copy by the total displacement so the
// position does not accumulate rounding.
// Contact (two-sided): the normal points from the closest surface point to the sphere centre and
// gap = distance - radius (gap < 0: overlap). resolve_mesh_contacts returns each touching face,
// edge and vertex of the mesh once: an edge or vertex counts only where no triangle around it
// reports a face (or, for a vertex, an edge) region, so a sphere rolling over a flat seam feels
// one continuous contact. Closest point: Ericson, Real-Time Collision Detection (2005), 5.1.5.
// Units: SI (m).
#pragma once
#include <array>
#include <span>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace dem::core {

// Vertices closer than kWeldRelativeTolerance * (bounding-box diagonal) are merged.
constexpr double kWeldRelativeTolerance = 1e-9;

struct TriMesh {
  std::string source_name;                         // file (or label) the mesh came from
  std::vector<Vec3> vertices;                      // welded, in order of first appearance
  std::vector<std::array<int, 3>> triangles;       // vertex ids, in the input order and winding
  std::vector<Vec3> normals;                       // unit, (v1 - v0) x (v2 - v0) direction
  std::vector<std::array<int, 2>> edges;           // undirected, lower vertex id first, sorted
  std::vector<std::array<int, 3>> triangle_edges;  // edge k joins corners k and (k + 1) % 3
  std::vector<int> edge_triangle_offsets;          // CSR: edges.size() + 1 entries
  std::vector<int> edge_triangles;                 // ascending per edge; > 2 = non-manifold
  std::vector<int> vertex_triangle_offsets;        // CSR: vertices.size() + 1 entries
  std::vector<int> vertex_triangles;               // ascending per vertex
  Vec3 box_min = Vec3::Zero();                     // axis-aligned bounding box
  Vec3 box_max = Vec3::Zero();
  double weld_tolerance = 0.0;  // absolute (m)
};

// Welds and indexes a triangle soup. Throws InputError naming source_name for an empty list, a
// non-finite coordinate, or a degenerate triangle (two corners welded together, or height over
// its longest edge within the weld tolerance).
TriMesh build_tri_mesh(const std::vector<std::array<Vec3, 3>>& triangles,
                       const std::string& source_name,
                       double relative_weld_tolerance = kWeldRelativeTolerance);

std::span<const int> edge_triangles(const TriMesh& mesh, int edge);
std::span<const int> vertex_triangles(const TriMesh& mesh, int vertex);
int non_manifold_edge_count(const TriMesh& mesh);

// Every edge has exactly two triangles that run along it in opposite directions.
bool is_closed(const TriMesh& mesh);

// Volume enclosed by the mesh (positive for outward normals); meaningful for closed meshes only
// (for an open mesh it depends on the reference point, here the bounding-box centre).
double signed_volume(const TriMesh& mesh);

// Shifts vertices and bounding box by displacement (rigid wall motion).
void translate(TriMesh& mesh, const Vec3& displacement);

struct TriangleFeature {
  int triangle = -1;  // triangle the closest point was found on
  int kind = 0;       // kFaceFeature, kEdgeFeature or kVertexFeature
  int index = -1;     // triangle id (face), global edge id (edge), global vertex id (vertex)
};
constexpr int kFaceFeature = 0;
constexpr int kEdgeFeature = 1;
constexpr int kVertexFeature = 2;

// Closest point of triangle tri to p, and (if feature is not null) the Voronoi region it lies in.
Vec3 closest_point_on_triangle(const TriMesh& mesh, int tri, const Vec3& p,
                               TriangleFeature* feature);

struct MeshContact {
  Vec3 point;   // closest point on the mesh
  Vec3 normal;  // unit, from point towards the sphere centre
  double gap;   // distance - radius (m); negative = overlap
  TriangleFeature feature;
};

// Contacts of the sphere (centre, radius) with the candidate triangles whose gap < reach, each
// feature once (rules in the design comment; coincident points, within max(weld tolerance,
// 1e-9 radius), count once). Writes at most out.size() contacts, the deepest if more were found,
// ordered by (feature kind, feature index); returns how many were written. Edge and vertex rules
// look at every triangle around the feature, candidate or not, so the answer depends neither on
// the candidate order nor on duplicates in it. Cost: O(k^2) in the number k of candidates.
int resolve_mesh_contacts(const TriMesh& mesh, std::span<const int> candidate_triangles,
                          const Vec3& centre, double radius, std::span<MeshContact> out,
                          double reach = 0.0);

// Ids (ascending) of the triangles whose bounding box lies within distance of centre: a superset
// of those whose closest point is within distance. Brute force, O(triangles) per call: fine for
// walls of up to a few thousand triangles; larger meshes want a cell grid.
std::vector<int> triangles_near(const TriMesh& mesh, const Vec3& centre, double distance);

}  // namespace dem::core
