#include "core/tri_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "core/errors.hpp"

namespace dem::core {
namespace {

std::string format_point(const Vec3& p) { return str("(", p.x(), ", ", p.y(), ", ", p.z(), ")"); }

struct CellKey {
  std::int64_t i, j, k;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& key) const {
    const std::uint64_t h = static_cast<std::uint64_t>(key.i) * 73856093u ^
                            static_cast<std::uint64_t>(key.j) * 19349663u ^
                            static_cast<std::uint64_t>(key.k) * 83492791u;
    return static_cast<std::size_t>(h);
  }
};

// Merges points closer than tolerance into the lowest-numbered earlier vertex (deterministic:
// depends only on the input order). A hash grid of cell size >= tolerance makes it O(n).
class VertexWelder {
 public:
  VertexWelder(const Vec3& origin, double tolerance, double cell_size)
      : origin_(origin), tolerance_(tolerance), cell_size_(cell_size) {}

  int weld(const Vec3& p, std::vector<Vec3>& vertices) {
    const CellKey cell = cell_of(p);
    int found = -1;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          const auto it = grid_.find({cell.i + di, cell.j + dj, cell.k + dk});
          if (it == grid_.end()) continue;
          for (int v : it->second)
            if ((vertices[v] - p).norm() <= tolerance_ && (found < 0 || v < found)) found = v;
        }
    if (found >= 0) return found;
    vertices.push_back(p);
    grid_[cell].push_back(static_cast<int>(vertices.size()) - 1);
    return static_cast<int>(vertices.size()) - 1;
  }

 private:
  CellKey cell_of(const Vec3& p) const {
    const Vec3 s = (p - origin_) / cell_size_;
    return {static_cast<std::int64_t>(std::floor(s.x())),
            static_cast<std::int64_t>(std::floor(s.y())),
            static_cast<std::int64_t>(std::floor(s.z()))};
  }
  Vec3 origin_;
  double tolerance_;
  double cell_size_;
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid_;
};

void check_input(const std::vector<std::array<Vec3, 3>>& triangles, const std::string& source) {
  if (triangles.empty())
    throw InputError(str("mesh '", source, "': no triangles, expected at least one"));
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (!triangles[t][c].allFinite())
        throw InputError(str("mesh '", source, "': triangle ", t + 1, " corner ", c + 1,
                             " has a non-finite coordinate ", format_point(triangles[t][c]),
                             ", expected finite numbers"));
}

void check_not_degenerate(const TriMesh& mesh, int t) {
  const auto& tri = mesh.triangles[t];
  const Vec3& a = mesh.vertices[tri[0]];
  const Vec3& b = mesh.vertices[tri[1]];
  const Vec3& c = mesh.vertices[tri[2]];
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  const bool welded = tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0];
  const double height = welded ? 0.0 : (b - a).cross(c - a).norm() / longest;
  if (welded || !(height > mesh.weld_tolerance))
    throw InputError(str("mesh '", mesh.source_name, "': triangle ", t + 1,
                         " is degenerate (zero area within the weld tolerance ",
                         mesh.weld_tolerance, " m): corners ", format_point(a), ", ",
                         format_point(b), ", ", format_point(c),
                         "; expected three distinct, non-collinear corners"));
}

void build_edges(TriMesh& mesh) {
  struct EdgeRef {
    int lo, hi, tri, corner;
  };
  std::vector<EdgeRef> refs;
  refs.reserve(3 * mesh.triangles.size());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = mesh.triangles[t][k];
      const int v = mesh.triangles[t][(k + 1) % 3];
      refs.push_back({std::min(u, v), std::max(u, v), t, k});
    }
  std::sort(refs.begin(), refs.end(), [](const EdgeRef& x, const EdgeRef& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.tri != y.tri ? x.tri < y.tri : x.corner < y.corner;
  });
  mesh.triangle_edges.assign(mesh.triangles.size(), {-1, -1, -1});
  mesh.edge_triangle_offsets.assign(1, 0);
  for (std::size_t r = 0; r < refs.size(); ++r) {
    if (r == 0 || refs[r].lo != refs[r - 1].lo || refs[r].hi != refs[r - 1].hi) {
      if (r > 0) mesh.edge_triangle_offsets.push_back(static_cast<int>(mesh.edge_triangles.size()));
      mesh.edges.push_back({refs[r].lo, refs[r].hi});
    }
    mesh.triangle_edges[refs[r].tri][refs[r].corner] = static_cast<int>(mesh.edges.size()) - 1;
    mesh.edge_triangles.push_back(refs[r].tri);
  }
  mesh.edge_triangle_offsets.push_back(static_cast<int>(mesh.edge_triangles.size()));
}

void build_vertex_triangles(TriMesh& mesh) {
  const int n_vertices = static_cast<int>(mesh.vertices.size());
  mesh.vertex_triangle_offsets.assign(n_vertices + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (int v : tri) ++mesh.vertex_triangle_offsets[v + 1];
  for (int v = 0; v < n_vertices; ++v)
    mesh.vertex_triangle_offsets[v + 1] += mesh.vertex_triangle_offsets[v];
  mesh.vertex_triangles.assign(mesh.vertex_triangle_offsets.back(), -1);
  std::vector<int> fill(mesh.vertex_triangle_offsets.begin(),
                        mesh.vertex_triangle_offsets.end() - 1);
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int v : mesh.triangles[t]) mesh.vertex_triangles[fill[v]++] = t;
}

// One triangle's closest point to the sphere centre, with normal and gap (two-sided).
struct Classified {
  Vec3 point;
  Vec3 normal;
  double gap;
  TriangleFeature feature;
};

Classified classify(const TriMesh& mesh, int t, const Vec3& centre, double radius) {
  Classified out;
  out.point = closest_point_on_triangle(mesh, t, centre, &out.feature);
  const Vec3& n = mesh.normals[t];
  const double s = n.dot(centre - mesh.vertices[mesh.triangles[t][0]]);
  const Vec3 side_normal = s >= 0.0 ? Vec3(n) : Vec3(-n);
  const Vec3 d = centre - out.point;
  const double dist = out.feature.kind == kFaceFeature ? std::abs(s) : d.norm();
  // In the face region the offset is along n by construction: using n keeps the normal exact on
  // flat parts. A centre lying on an edge or vertex has no direction of its own.
  const bool use_face_normal =
      out.feature.kind == kFaceFeature || !(dist > 1e-12 * std::max(radius, mesh.weld_tolerance));
  out.normal = use_face_normal ? side_normal : Vec3(d / dist);
  out.gap = dist - radius;
  return out;
}

int feature_kind_on(const TriMesh& mesh, int t, const Vec3& centre,
                    const std::vector<Classified>& classified) {
  for (const Classified& c : classified)
    if (c.feature.triangle == t) return c.feature.kind;
  TriangleFeature feature;
  closest_point_on_triangle(mesh, t, centre, &feature);
  return feature.kind;
}

// Edge and vertex rules: a feature counts only where no triangle around it is closer in a
// lower-dimensional sense (face beats edge beats vertex), so shared features count once.
bool suppressed(const TriMesh& mesh, const TriangleFeature& f, const Vec3& centre,
                const std::vector<Classified>& classified) {
  if (f.kind == kFaceFeature) return false;
  const auto around =
      f.kind == kEdgeFeature ? edge_triangles(mesh, f.index) : vertex_triangles(mesh, f.index);
  for (int t : around)
    if (feature_kind_on(mesh, t, centre, classified) < f.kind) return true;
  return false;
}

bool feature_less(const MeshContact& x, const MeshContact& y) {
  if (x.feature.kind != y.feature.kind) return x.feature.kind < y.feature.kind;
  return x.feature.index < y.feature.index;
}

}  // namespace

TriMesh build_tri_mesh(const std::vector<std::array<Vec3, 3>>& triangles,
                       const std::string& source_name, double relative_weld_tolerance) {
  check_input(triangles, source_name);
  TriMesh mesh;
  mesh.source_name = source_name;
  mesh.box_min = mesh.box_max = triangles[0][0];
  for (const auto& tri : triangles)
    for (const Vec3& p : tri) {
      mesh.box_min = mesh.box_min.cwiseMin(p);
      mesh.box_max = mesh.box_max.cwiseMax(p);
    }
  const double diagonal = (mesh.box_max - mesh.box_min).norm();
  mesh.weld_tolerance = std::max(relative_weld_tolerance, 0.0) * diagonal;
  const double cell_size = mesh.weld_tolerance > 0.0 ? mesh.weld_tolerance
                           : diagonal > 0.0          ? diagonal * kWeldRelativeTolerance
                                                     : 1.0;
  VertexWelder welder(mesh.box_min, mesh.weld_tolerance, cell_size);
  mesh.triangles.reserve(triangles.size());
  for (const auto& tri : triangles)
    mesh.triangles.push_back({welder.weld(tri[0], mesh.vertices),
                              welder.weld(tri[1], mesh.vertices),
                              welder.weld(tri[2], mesh.vertices)});
  mesh.normals.reserve(triangles.size());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    check_not_degenerate(mesh, t);
    const auto& tri = mesh.triangles[t];
    const Vec3& a = mesh.vertices[tri[0]];
    mesh.normals.push_back(
        (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a).normalized());
  }
  build_edges(mesh);
  build_vertex_triangles(mesh);
  return mesh;
}

std::span<const int> edge_triangles(const TriMesh& mesh, int edge) {
  const int begin = mesh.edge_triangle_offsets[edge];
  const int end = mesh.edge_triangle_offsets[edge + 1];
  return {mesh.edge_triangles.data() + begin, static_cast<std::size_t>(end - begin)};
}

std::span<const int> vertex_triangles(const TriMesh& mesh, int vertex) {
  const int begin = mesh.vertex_triangle_offsets[vertex];
  const int end = mesh.vertex_triangle_offsets[vertex + 1];
  return {mesh.vertex_triangles.data() + begin, static_cast<std::size_t>(end - begin)};
}

int non_manifold_edge_count(const TriMesh& mesh) {
  int count = 0;
  for (int e = 0; e < static_cast<int>(mesh.edges.size()); ++e)
    if (edge_triangles(mesh, e).size() > 2) ++count;
  return count;
}

bool is_closed(const TriMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  for (int e = 0; e < static_cast<int>(mesh.edges.size()); ++e) {
    const auto tris = edge_triangles(mesh, e);
    if (tris.size() != 2) return false;
    bool forward[2];
    for (int side = 0; side < 2; ++side) {
      const int t = tris[side];
      const int k = static_cast<int>(
          std::find(mesh.triangle_edges[t].begin(), mesh.triangle_edges[t].end(), e) -
          mesh.triangle_edges[t].begin());
      forward[side] = mesh.triangles[t][k] == mesh.edges[e][0];
    }
    if (forward[0] == forward[1]) return false;
  }
  return true;
}

double signed_volume(const TriMesh& mesh) {
  const Vec3 origin = 0.5 * (mesh.box_min + mesh.box_max);
  double six_volume = 0.0;
  for (const auto& tri : mesh.triangles) {
    const Vec3 a = mesh.vertices[tri[0]] - origin;
    const Vec3 b = mesh.vertices[tri[1]] - origin;
    const Vec3 c = mesh.vertices[tri[2]] - origin;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

void translate(TriMesh& mesh, const Vec3& displacement) {
  for (Vec3& v : mesh.vertices) v += displacement;
  mesh.box_min += displacement;
  mesh.box_max += displacement;
}

// Ericson (2005) 5.1.5: test the Voronoi regions of the corners, then of the edges, then the
// face, using dot products of p against the edge vectors. Corner k is tri[k]; edge k runs from
// corner k to corner (k + 1) % 3, so AB is edge 0, BC edge 1, CA edge 2.
Vec3 closest_point_on_triangle(const TriMesh& mesh, int tri, const Vec3& p,
                               TriangleFeature* feature) {
  const auto& corner = mesh.triangles[tri];
  const Vec3& a = mesh.vertices[corner[0]];
  const Vec3& b = mesh.vertices[corner[1]];
  const Vec3& c = mesh.vertices[corner[2]];
  TriangleFeature found{tri, kFaceFeature, tri};
  const auto at_vertex = [&](int k) { found = {tri, kVertexFeature, corner[k]}; };
  const auto on_edge = [&](int k) { found = {tri, kEdgeFeature, mesh.triangle_edges[tri][k]}; };
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 ap = p - a, bp = p - b, cp = p - c;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  const double vc = d1 * d4 - d3 * d2;
  const double vb = d5 * d2 - d1 * d6;
  const double va = d3 * d6 - d5 * d4;
  Vec3 q;
  if (d1 <= 0.0 && d2 <= 0.0) {
    at_vertex(0);
    q = a;
  } else if (d3 >= 0.0 && d4 <= d3) {
    at_vertex(1);
    q = b;
  } else if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    on_edge(0);
    q = a + (d1 / (d1 - d3)) * ab;
  } else if (d6 >= 0.0 && d5 <= d6) {
    at_vertex(2);
    q = c;
  } else if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    on_edge(2);
    q = a + (d2 / (d2 - d6)) * ac;
  } else if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    on_edge(1);
    q = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  } else {
    const double inverse = 1.0 / (va + vb + vc);
    q = a + (vb * inverse) * ab + (vc * inverse) * ac;
  }
  if (feature) *feature = found;
  return q;
}

int resolve_mesh_contacts(const TriMesh& mesh, std::span<const int> candidate_triangles,
                          const Vec3& centre, double radius, std::span<MeshContact> out,
                          double reach) {
  const int n_triangles = static_cast<int>(mesh.triangles.size());
  // Called for every wall-contact entry of every step: the scratch lists keep their storage
  // from call to call (one set per thread), and an entry with no triangle in reach, the common
  // case in the skin, returns before the feature rules.
  thread_local std::vector<Classified> classified;
  thread_local std::vector<MeshContact> kept, unique;
  classified.clear();
  bool any_in_reach = false;
  for (int t : candidate_triangles) {
    DEM_CHECK(t >= 0 && t < n_triangles, "candidate triangle ", t, " of mesh ", mesh.source_name);
    // No closer than its plane: a triangle whose plane is out of reach is too (the margin covers
    // the rounding of an edge or vertex distance), and the feature rules below find its kind
    // without it (feature_kind_on).
    const double plane = std::abs(mesh.normals[t].dot(centre - mesh.vertices[mesh.triangles[t][0]]));
    if (plane * (1.0 - 1e-12) - radius >= reach) continue;
    classified.push_back(classify(mesh, t, centre, radius));
    any_in_reach = any_in_reach || classified.back().gap < reach;
  }
  if (!any_in_reach) return 0;
  kept.clear();
  for (const Classified& c : classified) {
    if (!(c.gap < reach) || suppressed(mesh, c.feature, centre, classified)) continue;
    kept.push_back({c.point, c.normal, c.gap, c.feature});
  }
  // Canonical order first, so the duplicates dropped below do not depend on candidate order.
  std::sort(kept.begin(), kept.end(), [](const MeshContact& x, const MeshContact& y) {
    if (x.feature.kind != y.feature.kind || x.feature.index != y.feature.index)
      return feature_less(x, y);
    return x.feature.triangle < y.feature.triangle;
  });
  const double same_point = std::max(mesh.weld_tolerance, 1e-9 * radius);
  unique.clear();
  for (const MeshContact& c : kept) {
    const bool duplicate = std::any_of(unique.begin(), unique.end(), [&](const MeshContact& u) {
      return (u.feature.kind == c.feature.kind && u.feature.index == c.feature.index) ||
             (u.point - c.point).norm() <= same_point;
    });
    if (!duplicate) unique.push_back(c);
  }
  if (unique.size() > out.size()) {
    std::sort(unique.begin(), unique.end(), [](const MeshContact& x, const MeshContact& y) {
      return x.gap != y.gap ? x.gap < y.gap : feature_less(x, y);
    });
    unique.resize(out.size());
    std::sort(unique.begin(), unique.end(), feature_less);
  }
  std::copy(unique.begin(), unique.end(), out.begin());
  return static_cast<int>(unique.size());
}

std::vector<int> triangles_near(const TriMesh& mesh, const Vec3& centre, double distance) {
  std::vector<int> near;
  const double limit = distance * distance;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 lo =
        mesh.vertices[tri[0]].cwiseMin(mesh.vertices[tri[1]]).cwiseMin(mesh.vertices[tri[2]]);
    const Vec3 hi =
        mesh.vertices[tri[0]].cwiseMax(mesh.vertices[tri[1]]).cwiseMax(mesh.vertices[tri[2]]);
    const Vec3 outside = (lo - centre).cwiseMax(centre - hi).cwiseMax(0.0);
    if (outside.squaredNorm() <= limit) near.push_back(t);
  }
  return near;
}

}  // namespace dem::core
