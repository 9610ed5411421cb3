#include "core/bubble_pack.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "core/errors.hpp"

namespace dem::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kMaxSamples = 4'000'000;  // per sampling pass

struct Samples {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;  // inward, unit (empty when not asked for)
};

double longest_edge(const TriMesh& mesh, int t) {
  const auto& tri = mesh.triangles[t];
  const Vec3& a = mesh.vertices[tri[0]];
  const Vec3& b = mesh.vertices[tri[1]];
  const Vec3& c = mesh.vertices[tri[2]];
  return std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
}

int split_of(const TriMesh& mesh, int t, double spacing) {
  const double k = std::ceil(longest_edge(mesh, t) / spacing);
  return static_cast<int>(std::clamp(k, 1.0, 1e6));
}

// Angle-weighted pseudo-normal of a vertex (outward; zero if the angles cancel).
Vec3 vertex_normal(const TriMesh& mesh, int v) {
  Vec3 sum = Vec3::Zero();
  for (int t : vertex_triangles(mesh, v)) {
    const auto& tri = mesh.triangles[t];
    const int corner = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
    const Vec3 e1 = mesh.vertices[tri[(corner + 1) % 3]] - mesh.vertices[v];
    const Vec3 e2 = mesh.vertices[tri[(corner + 2) % 3]] - mesh.vertices[v];
    const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
    sum += angle * mesh.normals[t];
  }
  const double norm = sum.norm();
  return norm > 0.0 ? Vec3(sum / norm) : Vec3::Zero();
}

// Step 1: vertices, then per triangle the centroids of its k x k split (barycentric grid
// a + u (b - a) + v (c - a): "up" cells at ((i + 1/3)/k, (j + 1/3)/k), "down" cells at
// ((i + 2/3)/k, (j + 2/3)/k)).
Samples sample_surface(const TriMesh& mesh, double spacing, bool with_normals, const char* what) {
  const int n_tri = static_cast<int>(mesh.triangles.size());
  std::int64_t count = static_cast<std::int64_t>(mesh.vertices.size());
  for (int t = 0; t < n_tri; ++t)
    count += std::int64_t{split_of(mesh, t, spacing)} * split_of(mesh, t, spacing);
  if (count > kMaxSamples)
    throw InputError(str("bubble pack of mesh '", mesh.source_name, "': the ", what, " spacing ",
                         spacing, " m needs ", count, " surface samples, more than ", kMaxSamples,
                         "; expected a larger sample_spacing (or ratio)"));
  Samples s;
  s.points.reserve(static_cast<std::size_t>(count));
  if (with_normals) s.normals.reserve(static_cast<std::size_t>(count));
  for (int v = 0; v < static_cast<int>(mesh.vertices.size()); ++v) {
    if (!with_normals) {
      s.points.push_back(mesh.vertices[v]);
      continue;
    }
    const Vec3 n = vertex_normal(mesh, v);
    if (n.squaredNorm() == 0.0) continue;
    s.points.push_back(mesh.vertices[v]);
    s.normals.push_back(-n);
  }
  for (int t = 0; t < n_tri; ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3& a = mesh.vertices[tri[0]];
    const Vec3 ab = mesh.vertices[tri[1]] - a;
    const Vec3 ac = mesh.vertices[tri[2]] - a;
    const int k = split_of(mesh, t, spacing);
    const double inv = 1.0 / k;
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        s.points.push_back(a + ((i + 1.0 / 3.0) * inv) * ab + ((j + 1.0 / 3.0) * inv) * ac);
        if (i + j < k - 1)
          s.points.push_back(a + ((i + 2.0 / 3.0) * inv) * ab + ((j + 2.0 / 3.0) * inv) * ac);
      }
    if (with_normals) s.normals.resize(s.points.size(), -mesh.normals[t]);
  }
  return s;
}

// Static k-d tree over points (median split on the widest box side, leaves of <= 8 points).
class KdTree {
 public:
  explicit KdTree(const std::vector<Vec3>& points) : points_(points) {
    order_.resize(points.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    nodes_.reserve(2 * points.size() / kLeaf + 2);
    if (!points.empty()) build(0, static_cast<int>(points.size()));
    sorted_.reserve(points.size());
    for (int i : order_) sorted_.push_back(points[i]);
  }

  // Step 2: min over points q with t = (q - p).n > 0 of |q - p|^2 / (2 t); +inf if none.
  // The points q with that value below r are those strictly inside the ball of radius r centred
  // at p + r n; these balls are nested as r shrinks, so a node that misses the current ball is
  // never needed again.
  double shrinking_ball_radius(const Vec3& p, const Vec3& n) const {
    double r = kInf;
    if (nodes_.empty()) return r;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    const double far = (nodes_[0].hi - nodes_[0].lo).norm();
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!may_contain(node, p, n, r)) continue;
      if (node.left < 0) {
        for (int i = node.begin; i < node.end; ++i) {
          const Vec3 d = sorted_[i] - p;
          const double t = d.dot(n);
          if (t > 0.0) r = std::min(r, d.squaredNorm() / (2.0 * t));
        }
        continue;
      }
      const Vec3 c = p + (r < kInf ? r : far) * n;
      const bool left_first =
          box_distance2(nodes_[node.left], c) <= box_distance2(nodes_[node.right], c);
      DEM_ASSERT(top + 2 <= 128);
      stack[top++] = left_first ? node.right : node.left;  // the nearer one is popped first
      stack[top++] = left_first ? node.left : node.right;
    }
    return r;
  }

 private:
  static constexpr int kLeaf = 8;
  struct Node {
    Vec3 lo, hi;
    int begin, end;
    int left = -1, right = -1;
  };

  static double box_distance2(const Node& node, const Vec3& c) {
    return (c.cwiseMax(node.lo).cwiseMin(node.hi) - c).squaredNorm();
  }

  static bool may_contain(const Node& node, const Vec3& p, const Vec3& n, double r) {
    if (r < kInf) return box_distance2(node, p + r * n) < r * r;
    double reach = -p.dot(n);  // max over the box of (x - p).n > 0: half-space test
    for (int k = 0; k < 3; ++k) reach += std::max(node.lo[k] * n[k], node.hi[k] * n[k]);
    return reach > 0.0;
  }

  int build(int begin, int end) {
    Node node;
    node.begin = begin;
    node.end = end;
    node.lo = node.hi = points_[order_[begin]];
    for (int i = begin + 1; i < end; ++i) {
      node.lo = node.lo.cwiseMin(points_[order_[i]]);
      node.hi = node.hi.cwiseMax(points_[order_[i]]);
    }
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(node);
    if (end - begin <= kLeaf) return id;
    int axis = 0;
    const Vec3 side = node.hi - node.lo;
    if (side[1] > side[axis]) axis = 1;
    if (side[2] > side[axis]) axis = 2;
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](int a, int b) {
                       const double xa = points_[a][axis], xb = points_[b][axis];
                       return xa != xb ? xa < xb : a < b;
                     });
    const int left = build(begin, mid);
    const int right = build(mid, end);
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  const std::vector<Vec3>& points_;
  std::vector<int> order_;
  std::vector<Vec3> sorted_;
  std::vector<Node> nodes_;
};

struct Pass {
  Samples samples;
  std::vector<double> radii;  // shrinking-ball radius per sample (+inf: none)
  double r_max = 0.0;
};

Pass shrinking_balls(const TriMesh& mesh, double spacing) {
  Pass pass;
  pass.samples = sample_surface(mesh, spacing, true, "sample");
  const KdTree tree(pass.samples.points);
  pass.radii.resize(pass.samples.points.size());
  for (std::size_t i = 0; i < pass.radii.size(); ++i) {
    pass.radii[i] = tree.shrinking_ball_radius(pass.samples.points[i], pass.samples.normals[i]);
    if (pass.radii[i] < kInf) pass.r_max = std::max(pass.r_max, pass.radii[i]);
  }
  return pass;
}

struct Candidate {
  Vec3 centre;
  double radius;
  int sample;
};

bool before(const Candidate& x, const Candidate& y) {
  if (x.radius != y.radius) return x.radius > y.radius;
  for (int k = 0; k < 3; ++k)
    if (x.centre[k] != y.centre[k]) return x.centre[k] < y.centre[k];
  return x.sample < y.sample;
}

// Step 4: accept s unless inside an accepted t or meeting one at a valley angle above phi_d:
// psi = 180 - theta <= phi_d  <=>  cos(theta) <= cos(180 deg - phi_d) = -cos(phi_d).
bool acceptable(const Candidate& s, const std::vector<Vec3>& centres,
                const std::vector<double>& radii, double cos_theta_max) {
  for (std::size_t t = 0; t < centres.size(); ++t) {
    const double rt = radii[t];
    const double d = (s.centre - centres[t]).norm();
    if (!(d < s.radius + rt)) continue;
    if (d + s.radius <= rt) return false;
    const double cos_theta = (s.radius * s.radius + rt * rt - d * d) / (2.0 * s.radius * rt);
    if (cos_theta > cos_theta_max) return false;
  }
  return true;
}

void check_params(const TriMesh& mesh, const BubblePackParams& p) {
  auto fail = [&](const char* name, double value, const char* allowed) {
    throw InputError(str("bubble pack of mesh '", mesh.source_name, "': ", name, " = ", value,
                         " is out of range, expected ", allowed));
  };
  if (!(p.ratio > 0.0 && p.ratio < 1.0)) fail("ratio", p.ratio, "a number in (0, 1)");
  if (!(p.distance_deg > 0.0 && p.distance_deg < 180.0))
    fail("distance_deg", p.distance_deg, "a number of degrees in (0, 180)");
  if (p.max_pebbles < 0) fail("max_pebbles", p.max_pebbles, "0 (no cap) or a positive integer");
  if (!(std::isfinite(p.sample_spacing) && p.sample_spacing >= 0.0))
    fail("sample_spacing", p.sample_spacing, "0 (auto) or a positive length");
  if (p.volume_columns < 16 || p.volume_columns > 4096)
    fail("volume_columns", p.volume_columns, "an integer in [16, 4096]");
}

void check_mesh(const TriMesh& mesh, double volume) {
  if (!is_closed(mesh))
    throw InputError(str("bubble pack of mesh '", mesh.source_name, "': the mesh is not closed (",
                         non_manifold_edge_count(mesh),
                         " non-manifold edges; every edge must have exactly two triangles "
                         "running along it in opposite directions), expected a watertight "
                         "surface"));
  if (!(volume > 0.0))
    throw InputError(str("bubble pack of mesh '", mesh.source_name, "': signed volume ", volume,
                         " is not positive: the triangles face inwards, expected outward "
                         "winding (counter-clockwise seen from outside)"));
}

}  // namespace

double estimate_union_volume(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                             int columns) {
  DEM_CHECK(centres.size() == radii.size(), "one radius per centre");
  DEM_CHECK(columns >= 1 && columns <= 65536, "columns = ", columns);
  if (centres.empty()) return 0.0;
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    DEM_CHECK(radii[i] > 0.0 && std::isfinite(radii[i]) && centres[i].allFinite(), "sphere ", i);
    lo = lo.cwiseMin(centres[i] - Vec3::Constant(radii[i]));
    hi = hi.cwiseMax(centres[i] + Vec3::Constant(radii[i]));
  }
  const double h = std::max(hi.x() - lo.x(), hi.y() - lo.y()) / columns;
  const int nx = std::clamp(static_cast<int>(std::ceil((hi.x() - lo.x()) / h)), 1, columns);
  const int ny = std::clamp(static_cast<int>(std::ceil((hi.y() - lo.y()) / h)), 1, columns);
  struct Interval {
    int column;
    double z0, z1;
  };
  std::vector<Interval> row;
  double total = 0.0;
  for (int i = 0; i < nx; ++i) {  // one x-row of columns at a time: memory O(spheres * ny)
    const double x = lo.x() + (i + 0.5) * h;
    row.clear();
    for (std::size_t s = 0; s < centres.size(); ++s) {
      const double dx = x - centres[s].x();
      const double w2 = radii[s] * radii[s] - dx * dx;
      if (!(w2 > 0.0)) continue;
      const double w = std::sqrt(w2);
      const int j0 =
          std::max(0, static_cast<int>(std::ceil((centres[s].y() - w - lo.y()) / h - 0.5)));
      const int j1 =
          std::min(ny - 1, static_cast<int>(std::floor((centres[s].y() + w - lo.y()) / h - 0.5)));
      for (int j = j0; j <= j1; ++j) {
        const double dy = lo.y() + (j + 0.5) * h - centres[s].y();
        const double s2 = w2 - dy * dy;
        if (!(s2 > 0.0)) continue;
        const double half = std::sqrt(s2);
        row.push_back({j, centres[s].z() - half, centres[s].z() + half});
      }
    }
    std::sort(row.begin(), row.end(), [](const Interval& a, const Interval& b) {
      if (a.column != b.column) return a.column < b.column;
      return a.z0 != b.z0 ? a.z0 < b.z0 : a.z1 < b.z1;
    });
    for (std::size_t k = 0; k < row.size();) {  // merge the intervals of each column
      const int column = row[k].column;
      double start = row[k].z0, end = row[k].z1;
      for (++k; k < row.size() && row[k].column == column; ++k) {
        if (row[k].z0 > end) {
          total += end - start;
          start = row[k].z0;
        }
        end = std::max(end, row[k].z1);
      }
      total += end - start;
    }
  }
  return total * h * h;
}

BubblePackResult bubble_pack(const TriMesh& mesh, const BubblePackParams& p) {
  check_params(mesh, p);
  const double volume = signed_volume(mesh);
  check_mesh(mesh, volume);
  BubblePackResult out;
  out.mesh_volume = volume;
  out.equivalent_radius = std::cbrt(3.0 * volume / (4.0 * std::numbers::pi));

  // Steps 1-2, with the automatic spacing ratio * r_max / 2 from a coarse first pass.
  double spacing = p.sample_spacing;
  Pass pass;
  if (spacing > 0.0) {
    pass = shrinking_balls(mesh, spacing);
  } else {
    const double coarse = out.equivalent_radius / 8.0;
    pass = shrinking_balls(mesh, coarse);
    spacing = std::min(coarse, p.ratio * pass.r_max / 2.0);
    if (spacing < coarse) pass = shrinking_balls(mesh, spacing);
  }
  if (!(pass.r_max > 0.0))
    throw InputError(str("bubble pack of mesh '", mesh.source_name,
                         "': no inscribed ball found (degenerate mesh?)"));
  out.sample_spacing = spacing;
  out.samples = static_cast<int>(pass.samples.points.size());
  out.r_max = pass.r_max;

  // Step 3.
  std::vector<Candidate> candidates;
  const double r_min = p.ratio * pass.r_max;
  for (std::size_t i = 0; i < pass.radii.size(); ++i)
    if (pass.radii[i] < kInf && pass.radii[i] >= r_min)
      candidates.push_back({pass.samples.points[i] + pass.radii[i] * pass.samples.normals[i],
                            pass.radii[i], static_cast<int>(i)});
  std::sort(candidates.begin(), candidates.end(), before);
  out.candidates = static_cast<int>(candidates.size());

  // Step 4.
  const double cos_theta_max = -std::cos(p.distance_deg * std::numbers::pi / 180.0);
  for (const Candidate& s : candidates) {
    if (p.max_pebbles > 0 && static_cast<int>(out.centres.size()) >= p.max_pebbles) break;
    if (!acceptable(s, out.centres, out.radii, cos_theta_max)) continue;
    out.centres.push_back(s.centre);
    out.radii.push_back(s.radius);
  }

  // Step 5: quality.
  out.union_volume = estimate_union_volume(out.centres, out.radii, p.volume_columns);
  out.union_volume_ratio = out.union_volume / volume;
  const Samples quality = sample_surface(mesh, spacing / 2.0, false, "quality sample");
  out.quality_samples = static_cast<int>(quality.points.size());
  for (const Vec3& x : quality.points) {
    double signed_distance = kInf;  // min over pebbles of |x - c| - r
    for (std::size_t t = 0; t < out.centres.size(); ++t)
      signed_distance = std::min(signed_distance, (x - out.centres[t]).norm() - out.radii[t]);
    if (signed_distance >= 0.0)
      out.max_surface_gap = std::max(out.max_surface_gap, signed_distance);
    else
      out.max_protrusion = std::max(out.max_protrusion, -signed_distance);
  }
  out.max_surface_deviation = std::max(out.max_surface_gap, out.max_protrusion);
  out.max_surface_deviation_relative = out.max_surface_deviation / out.equivalent_radius;
  return out;
}

}  // namespace dem::core
