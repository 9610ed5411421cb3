#include "cases/snapshot_walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cases/snapshot_records.hpp"

namespace dem::cases {
namespace {

using core::Vec3;

// Two unit vectors that make (u, v, n) a right-handed orthonormal frame.
std::pair<Vec3, Vec3> frame_around(const Vec3& n) {
  const Vec3 away = std::fabs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = n.cross(away).normalized();
  return {u, n.cross(u)};
}

// Lowest and highest value of (corner - origin) . direction over the 8 corners of the box.
std::pair<double, double> shadow(const Box& box, const Vec3& origin, const Vec3& direction) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? box.hi.x() : box.lo.x(), (c & 2) ? box.hi.y() : box.lo.y(),
                      (c & 4) ? box.hi.z() : box.lo.z());
    const double t = (corner - origin).dot(direction);
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  return {lo, hi};
}

std::vector<Triangle> plane_triangles(const core::Wall& w, const Box& box) {
  if (box.empty()) return {};
  const auto [u, v] = frame_around(w.normal);
  const auto [a0, a1] = shadow(box, w.origin, u);
  const auto [b0, b1] = shadow(box, w.origin, v);
  const auto at = [&](double a, double b) { return Vec3(w.origin + a * u + b * v); };
  // Counter-clockwise in (u, v): the triangles' normals are the plane's.
  return {{at(a0, b0), at(a1, b0), at(a1, b1)}, {at(a0, b0), at(a1, b1), at(a0, b1)}};
}

// An open cylinder end (core::Wall and io::CaseConfig leave it infinite).
bool unbounded(double end) { return std::isinf(end); }

std::vector<Triangle> cylinder_triangles(const core::Wall& w, const Box& box) {
  double lo = w.axial_lo, hi = w.axial_hi;
  if (unbounded(lo) || unbounded(hi)) {
    if (box.empty()) return {};
    const auto [s0, s1] = shadow(box, w.origin, w.normal);
    if (unbounded(lo)) lo = s0;
    if (unbounded(hi)) hi = s1;
  }
  if (!(lo < hi)) return {};
  const auto [u, v] = frame_around(w.normal);
  const auto at = [&](int segment, double s) {
    const double angle = 2.0 * std::numbers::pi * segment / kCylinderSegments;
    return Vec3(w.origin + s * w.normal + w.radius * (std::cos(angle) * u + std::sin(angle) * v));
  };
  std::vector<Triangle> out;
  for (int k = 0; k < kCylinderSegments; ++k) {  // normals point away from the axis
    out.push_back({at(k, lo), at(k + 1, lo), at(k + 1, hi)});
    out.push_back({at(k, lo), at(k + 1, hi), at(k, hi)});
  }
  return out;
}

std::vector<Triangle> mesh_triangles(const core::Wall& w) {
  std::vector<Triangle> out;
  for (const std::array<int, 3>& t : w.mesh->triangles)
    out.push_back({w.mesh->vertices[t[0]] + w.origin, w.mesh->vertices[t[1]] + w.origin,
                   w.mesh->vertices[t[2]] + w.origin});
  return out;
}

}  // namespace

Box pebble_box(const core::State& s, core::Collectives& collectives) {
  const core::PebbleStore& pb = s.pebbles;
  Box box{Vec3::Constant(std::numeric_limits<double>::infinity()),
          Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (std::size_t i = 0; i < pb.n_owned; ++i) {
    box.lo = box.lo.cwiseMin(pb.x[i] - Vec3::Constant(pb.r[i]));
    box.hi = box.hi.cwiseMax(pb.x[i] + Vec3::Constant(pb.r[i]));
  }
  for (int c = 0; c < 3; ++c) {
    box.lo[c] = collectives.min(box.lo[c]);
    box.hi[c] = collectives.max(box.hi[c]);
  }
  return box;
}

std::vector<Triangle> wall_triangles(const core::Wall& wall, const Box& pebbles) {
  switch (wall.kind) {
    case core::WallKind::kPlane:
      return plane_triangles(wall, pebbles);
    case core::WallKind::kCylinder:
      return cylinder_triangles(wall, pebbles);
    case core::WallKind::kMesh:
      return mesh_triangles(wall);
  }
  return {};
}

WallRecords wall_records(const std::vector<core::Wall>& walls, const Box& pebbles) {
  WallRecords out;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    for (const Triangle& t : wall_triangles(walls[w], pebbles)) {
      for (const Vec3& corner : t) append(out.corners, corner);
      append(out.force, walls[w].force);
      out.wall.push_back(static_cast<std::int32_t>(w));
    }
  }
  return out;
}

}  // namespace dem::cases
