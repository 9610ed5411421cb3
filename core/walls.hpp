// Walls: rigid boundaries replicated on every rank (DESIGN.md "Data model").
// Kinds: an infinite plane (one-sided, its normal points into the material), a cylinder (contact
// on the inside or the outside, optionally bounded along its axis) and a bounded triangle mesh
// (STL/OBJ). A wall moves with a prescribed translational velocity (a cylinder also with a radial
// velocity); later a servo sets these velocities. Each wall reports the force and torque that the
// pebbles exert on it (torque about its reference point), summed exactly over all ranks.
// Geometry query convention: the touch point lies on the wall surface, the normal points from the
// wall to the pebble centre, gap = distance - R (MODELS.md section 0, piece 1 = the wall).
#pragma once
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/tri_mesh.hpp"
#include "core/types.hpp"

namespace dem::core {

enum class WallKind { kPlane, kCylinder, kMesh };

struct WallTouch {
  Vec3 point;   // closest point on the wall surface
  Vec3 normal;  // unit, wall -> pebble centre
  double gap;   // distance - radius
};

struct Wall {
  std::string name;
  WallKind kind = WallKind::kPlane;
  int material = -1;
  Vec3 origin = Vec3::Zero();   // plane point / cylinder axis point / mesh translation
  Vec3 normal = Vec3::UnitZ();  // plane normal / cylinder axis (unit)
  double radius = 0.0;          // cylinder
  double axial_lo = -std::numeric_limits<double>::infinity();  // cylinder extent along the axis,
  double axial_hi = std::numeric_limits<double>::infinity();   // relative to origin
  bool inside = true;           // cylinder: pebbles inside (true) or outside
  std::shared_ptr<const TriMesh> mesh;  // vertices in the mesh frame; world = mesh + origin
  // Mesh: act only on the side its triangle normals point to. A pebble whose centre has gone
  // behind a face (e.g. a clump just put in place of a sphere at a box wall) is pushed back to
  // the front, by the depth of its centre plus its radius; behind an edge or a vertex nothing.
  bool one_sided = false;
  // An inactive wall touches nothing (a temporary wall of a stage, a platen put away); stages
  // switch it, and the list rebuild that follows drops or finds its contacts.
  bool active = true;
  Vec3 velocity = Vec3::Zero();
  double radial_velocity = 0.0;  // cylinder: d(radius)/dt
  Vec3 origin_at_rebuild = Vec3::Zero();
  double radius_at_rebuild = 0.0;
  Vec3 force = Vec3::Zero();   // reaction on the wall (global, exact sum)
  Vec3 torque = Vec3::Zero();  // about origin
  double contact_stiffness = 0.0;  // sum of kn over its contacts (global), for servo control
  double normal_force = 0.0;  // sum of the normal contact forces pressing on it (N, global)

  // Velocity of the wall surface at a point of it.
  Vec3 surface_velocity(const Vec3& p) const;
  // Moves the wall by one step of its velocities.
  void advance(double dt);
  // How far the wall surface moved since the last rebuild (bounds the change of any gap).
  double moved_since_rebuild() const;
  void mark_rebuild();
};

// The highest pebble top (z + r) over pebbles [0, n) whose plan disc overlaps the x-y bounding
// box of a mesh wall in the world; -infinity if none (with a global max: where a footing is set
// down on a bed, [stages.walls] place_above).
double highest_pebble_top_under(const Wall& wall, std::span<const Vec3> x, std::span<const double> r);

// Up to out.size() touches of a sphere (centre c, radius r) with the wall whose gap < reach.
// tris: candidate triangles of a mesh wall (ignored otherwise). Returns the number written.
int wall_touches(const Wall& wall, std::span<const int> tris, const Vec3& c, double r, double reach,
                 std::span<WallTouch> out);
// Candidate triangles of a mesh wall within r + reach of the sphere (empty for other kinds).
std::vector<int> wall_candidate_triangles(const Wall& wall, const Vec3& c, double distance);

}  // namespace dem::core
