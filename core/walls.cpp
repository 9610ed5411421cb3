#include "core/walls.hpp"

#include <array>
#include <cmath>

namespace dem::core {

Vec3 Wall::surface_velocity(const Vec3& p) const {
  if (kind != WallKind::kCylinder || radial_velocity == 0.0) return velocity;
  Vec3 d = p - origin;
  d -= d.dot(normal) * normal;
  const double rho = d.norm();
  return rho > 0.0 ? Vec3(velocity + radial_velocity * d / rho) : velocity;
}

void Wall::advance(double dt) {
  origin += dt * velocity;
  if (kind == WallKind::kCylinder) radius += dt * radial_velocity;
}

double Wall::moved_since_rebuild() const {
  return (origin - origin_at_rebuild).norm() + std::fabs(radius - radius_at_rebuild);
}

void Wall::mark_rebuild() {
  origin_at_rebuild = origin;
  radius_at_rebuild = radius;
}

namespace {

int plane_touch(const Wall& w, const Vec3& c, double r, double reach, std::span<WallTouch> out) {
  const double d = (c - w.origin).dot(w.normal);
  const double gap = d - r;
  if (gap >= reach || out.empty()) return 0;
  out[0] = {c - d * w.normal, w.normal, gap};
  return 1;
}

int cylinder_touch(const Wall& w, const Vec3& c, double r, double reach,
                   std::span<WallTouch> out) {
  const Vec3 rel = c - w.origin;
  const double s = rel.dot(w.normal);
  if (s < w.axial_lo || s > w.axial_hi || out.empty()) return 0;
  const Vec3 radial = rel - s * w.normal;
  const double rho = radial.norm();
  if (rho == 0.0) return 0;  // on the axis: no defined normal (only reachable for tiny cylinders)
  const Vec3 e = radial / rho;
  const double gap = w.inside ? (w.radius - rho) - r : (rho - w.radius) - r;
  if (gap >= reach) return 0;
  const Vec3 point = w.origin + s * w.normal + w.radius * e;
  out[0] = {point, w.inside ? Vec3(-e) : e, gap};
  return 1;
}

int mesh_touch(const Wall& w, std::span<const int> tris, const Vec3& c, double r, double reach,
               std::span<WallTouch> out) {
  std::array<MeshContact, 8> found;
  const std::size_t cap = std::min(out.size(), found.size());
  const int n = resolve_mesh_contacts(*w.mesh, tris, c - w.origin, r,
                                      std::span<MeshContact>(found.data(), cap), reach);
  int kept = 0;
  for (int k = 0; k < n; ++k) {
    MeshContact m = found[k];
    if (w.one_sided) {
      const Vec3& face = w.mesh->normals[m.feature.triangle];
      if (m.normal.dot(face) < 0.0) {  // the centre is behind
        if (m.feature.kind != kFaceFeature) continue;
        m.gap = -(m.gap + r) - r;  // depth of the centre behind the face, plus the radius
        m.normal = face;
        if (m.gap >= reach) continue;
      }
    }
    out[kept++] = {m.point + w.origin, m.normal, m.gap};
  }
  return kept;
}

}  // namespace

int wall_touches(const Wall& wall, std::span<const int> tris, const Vec3& c, double r,
                 double reach, std::span<WallTouch> out) {
  switch (wall.kind) {
    case WallKind::kPlane: return plane_touch(wall, c, r, reach, out);
    case WallKind::kCylinder: return cylinder_touch(wall, c, r, reach, out);
    case WallKind::kMesh: return mesh_touch(wall, tris, c, r, reach, out);
  }
  return 0;
}

std::vector<int> wall_candidate_triangles(const Wall& wall, const Vec3& c, double distance) {
  if (wall.kind != WallKind::kMesh) return {};
  return triangles_near(*wall.mesh, c - wall.origin, distance);
}

double highest_pebble_top_under(const Wall& wall, std::span<const Vec3> x, std::span<const double> r) {
  const Vec3 lo = wall.mesh->box_min + wall.origin, hi = wall.mesh->box_max + wall.origin;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i].x() + r[i] > lo.x() && x[i].x() - r[i] < hi.x() && x[i].y() + r[i] > lo.y() &&
        x[i].y() - r[i] < hi.y())
      top = std::max(top, x[i].z() + r[i]);
  return top;
}

}  // namespace dem::core
