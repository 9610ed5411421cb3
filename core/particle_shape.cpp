#include "core/particle_shape.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "core/counter_rng.hpp"
#include "core/errors.hpp"

namespace dem::core {
namespace {

struct IndexedMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Icosahedron (vertices (0, +-1, +-phi) and cyclic permutations), faces wound outwards,
// subdivided `level` times by edge midpoints pushed back onto the unit sphere.
IndexedMesh unit_icosphere(int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  IndexedMesh m;
  m.vertices = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
                Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
                Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  for (Vec3& v : m.vertices) v.normalize();
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;  // ordered: vertex ids depend on input only
    auto mid = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      const int id = static_cast<int>(m.vertices.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& [a, b, c] : m.triangles) {
      const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  return m;
}

std::vector<std::array<Vec3, 3>> to_soup(const IndexedMesh& m) {
  std::vector<std::array<Vec3, 3>> soup;
  soup.reserve(m.triangles.size());
  for (const auto& [a, b, c] : m.triangles)
    soup.push_back({m.vertices[a], m.vertices[b], m.vertices[c]});
  return soup;
}

// Volume, centroid and second moment about the centroid, C' = C - V cc^T, from signed
// tetrahedra (origin, a, b, c) (MODELS.md c.1, surfcalculate).
struct Moments {
  double volume = 0.0;
  Vec3 centroid = Vec3::Zero();
  Mat3 second = Mat3::Zero();
};

Moments moments(const IndexedMesh& m) {
  Moments out;
  Vec3 first = Vec3::Zero();
  Mat3 c = Mat3::Zero();
  for (const auto& [ia, ib, ic] : m.triangles) {
    const Vec3& a = m.vertices[ia];
    const Vec3& b = m.vertices[ib];
    const Vec3& cc = m.vertices[ic];
    const double vt = a.dot(b.cross(cc)) / 6.0;
    const Vec3 s = a + b + cc;
    out.volume += vt;
    first += vt * s / 4.0;
    c += (vt / 20.0) *
         (a * a.transpose() + b * b.transpose() + cc * cc.transpose() + s * s.transpose());
  }
  out.centroid = first / out.volume;
  out.second = c - out.volume * out.centroid * out.centroid.transpose();
  return out;
}

// Smallest tetrahedron volume (o, a, b, c) over the triangles: > 0 for a mesh star-shaped about
// o with every triangle facing outwards.
double smallest_tetrahedron(const IndexedMesh& m, const Vec3& o) {
  double smallest = std::numeric_limits<double>::infinity();
  for (const auto& [ia, ib, ic] : m.triangles) {
    const Vec3 a = m.vertices[ia] - o, b = m.vertices[ib] - o, c = m.vertices[ic] - o;
    smallest = std::min(smallest, a.dot(b.cross(c)) / 6.0);
  }
  return smallest;
}

// Principal axes as columns, second moments descending, right-handed, each axis with its
// largest-magnitude component positive (a fixed choice of the eigenvector signs).
Mat3 principal_axes(const Mat3& second) {
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(second);
  DEM_CHECK(solver.info() == Eigen::Success, "eigen-decomposition of the second moment");
  Mat3 axes;
  for (int k = 0; k < 3; ++k) {
    Vec3 v = solver.eigenvectors().col(2 - k);  // eigenvalues come ascending
    int big = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(v[i]) > std::abs(v[big])) big = i;
    if (v[big] < 0.0) v = -v;
    axes.col(k) = v;
  }
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  return axes;
}

// Edge flips until no edge is reflex (Lawson-style flipping towards the convex hull of the
// vertices, which all lie on the convex body): the cuts leave the icosphere's diagonals crossing
// the creases between facets, half of them dented. Edge ab with triangles (a, b, c), (b, a, d)
// is reflex when d lies above the plane of (a, b, c) by more than tolerance; it becomes cd with
// triangles (c, a, d), (d, b, c). Each flip adds the tetrahedron abcd, so the volume grows and
// the loop ends. A flip is skipped if cd is already an edge or a new triangle would not face away
// from the centre (tetrahedron with the origin <= 0). Returns the number of flips.
int flip_reflex_edges(IndexedMesh& m, double tolerance) {
  using Edge = std::pair<int, int>;
  auto key = [](int a, int b) { return Edge(std::min(a, b), std::max(a, b)); };
  std::map<Edge, std::array<int, 2>> edges;  // ordered: the flip order depends on the input only
  for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] = edges.try_emplace(key(m.triangles[t][k], m.triangles[t][(k + 1) % 3]),
                                           std::array<int, 2>{t, -1});
      if (!fresh) it->second[1] = t;
    }
  auto opposite = [&](int t, int a, int b) {
    for (int v : m.triangles[t])
      if (v != a && v != b) return v;
    return -1;
  };
  auto runs_a_to_b = [&](int t, int a, int b) {
    const auto& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (tri[k] == a && tri[(k + 1) % 3] == b) return true;
    return false;
  };
  auto outward = [&](int a, int b, int c) {
    const Vec3& pa = m.vertices[a];
    return pa.dot(m.vertices[b].cross(m.vertices[c])) > 0.0;
  };
  int flips = 0;
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<Edge> keys;
    keys.reserve(edges.size());
    for (const auto& entry : edges) keys.push_back(entry.first);
    for (const Edge& e : keys) {
      const auto it = edges.find(e);
      if (it == edges.end()) continue;
      int t1 = it->second[0], t2 = it->second[1];
      int a = e.first, b = e.second;
      if (!runs_a_to_b(t1, a, b)) std::swap(a, b);
      const int c = opposite(t1, a, b), d = opposite(t2, a, b);
      const Vec3& pa = m.vertices[a];
      const Vec3 n = (m.vertices[b] - pa).cross(m.vertices[c] - pa);
      if (!(n.dot(m.vertices[d] - pa) > tolerance * n.norm())) continue;
      if (edges.count(key(c, d)) || !outward(c, a, d) || !outward(d, b, c)) continue;
      m.triangles[t1] = {c, a, d};
      m.triangles[t2] = {d, b, c};
      edges.erase(it);
      edges[key(c, d)] = {t1, t2};
      for (int& t : edges[key(b, c)]) t = t == t1 ? t2 : t;
      for (int& t : edges[key(a, d)]) t = t == t2 ? t1 : t;
      ++flips;
      changed = true;
    }
  }
  return flips;
}

void check_range(bool ok, const char* name, double value, const char* allowed) {
  if (!ok)
    throw InputError(
        str("angular particle: ", name, " = ", value, " is out of range, expected ", allowed));
}

}  // namespace

void validate(const AngularParticleParams& p) {
  check_range(std::isfinite(p.elongation) && p.elongation >= 1.0 && p.elongation <= 100.0,
              "elongation", p.elongation, "a number in [1, 100]");
  check_range(std::isfinite(p.flatness) && p.flatness >= 1.0 && p.flatness <= 100.0, "flatness",
              p.flatness, "a number in [1, 100]");
  check_range(p.facets >= 0 && p.facets <= 1000, "facets", p.facets, "an integer in [0, 1000]");
  check_range(std::isfinite(p.cut_depth) && p.cut_depth >= 0.0 && p.cut_depth < 1.0, "cut_depth",
              p.cut_depth, "a number in [0, 1)");
  check_range(p.subdivisions >= 0 && p.subdivisions <= 7, "subdivisions", p.subdivisions,
              "an integer in [0, 7]");
}

std::vector<std::array<Vec3, 3>> icosphere_soup(int subdivisions, double radius) {
  check_range(subdivisions >= 0 && subdivisions <= 7, "icosphere subdivisions", subdivisions,
              "an integer in [0, 7]");
  check_range(std::isfinite(radius) && radius > 0.0, "icosphere radius", radius,
              "a positive number");
  IndexedMesh m = unit_icosphere(subdivisions);
  for (Vec3& v : m.vertices) v *= radius;
  return to_soup(m);
}

std::vector<std::array<Vec3, 3>> angular_particle_soup(const AngularParticleParams& p) {
  validate(p);
  IndexedMesh m = unit_icosphere(p.subdivisions);
  // 2. Ellipsoid.
  const Vec3 semi_axes(1.0, 1.0 / p.elongation, 1.0 / (p.elongation * p.flatness));
  for (Vec3& v : m.vertices) v = v.cwiseProduct(semi_axes);
  // 3. Cuts, each along the rays from the centre.
  for (int k = 0; k < p.facets; ++k) {
    const auto id = static_cast<std::uint64_t>(k);
    const double z = 1.0 - 2.0 * counter_uniform(p.seed, kPurposeParticleShape, id, 0);
    const double phi =
        2.0 * std::numbers::pi * counter_uniform(p.seed, kPurposeParticleShape, id, 1);
    const double u = 1.0 - counter_uniform(p.seed, kPurposeParticleShape, id, 2);  // (0, 1]
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3 n(s * std::cos(phi), s * std::sin(phi), z);
    double support = -std::numeric_limits<double>::infinity();
    for (const Vec3& v : m.vertices) support = std::max(support, v.dot(n));
    const double d = (1.0 - p.cut_depth * u) * support;  // > 0: the origin stays inside
    for (Vec3& v : m.vertices) {
      const double h = v.dot(n);
      if (h > d) v *= d / h;
    }
  }
  flip_reflex_edges(m, 1e-9);
  DEM_CHECK(smallest_tetrahedron(m, Vec3::Zero()) > 0.0, "cut mesh stays star-shaped about 0");
  // 4. Principal frame, exact extents ratios, unit equivalent-sphere diameter.
  const Moments mo = moments(m);
  const Mat3 axes = principal_axes(mo.second);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (Vec3& v : m.vertices) {
    v = axes.transpose() * (v - mo.centroid);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 extent = hi - lo;
  const Vec3 stretch(1.0, extent.x() / (p.elongation * extent.y()),
                     extent.x() / (p.elongation * p.flatness * extent.z()));
  for (Vec3& v : m.vertices) v = v.cwiseProduct(stretch);
  const double scale = std::cbrt((std::numbers::pi / 6.0) / moments(m).volume);
  for (Vec3& v : m.vertices) v *= scale;
  // The map has a positive determinant: still star-shaped about the image of the old centre.
  const Vec3 centre = scale * (axes.transpose() * (-mo.centroid)).cwiseProduct(stretch);
  DEM_CHECK(smallest_tetrahedron(m, centre) > 0.0, "a positive stretch keeps the orientation");
  return to_soup(m);
}

}  // namespace dem::core
