#include "support/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/integrator.hpp"
#include "core/tri_mesh.hpp"

namespace dem::testing {

using core::Vec3;

core::Material test_material(double emod, double kratio, double friction, double density) {
  core::Material m;
  m.name = "solid";
  m.density = density;
  m.emod = emod;
  m.kratio = kratio;
  m.friction = friction;
  return m;
}

core::Material damped_test_material() {
  core::Material m = test_material(2e7, 1.5, 0.5);
  m.damp_normal = 0.2;
  m.damp_shear = 0.1;
  return m;
}

core::ClumpTemplate rod_template(const std::string& name, const std::vector<double>& offsets,
                                 double r, const core::Vec3& inertia) {
  core::ClumpTemplate t;
  t.name = name;
  t.bounding_radius = 0.0;
  for (const double x : offsets) {
    t.pebble_pos.emplace_back(x, 0.0, 0.0);
    t.pebble_radius.push_back(r);
    t.bounding_radius = std::max(t.bounding_radius, std::abs(x) + r);
  }
  t.volume = static_cast<double>(offsets.size()) * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  t.inertia = inertia;
  return t;
}

Scenario::Scenario(const core::Material& solid, const core::Material& wall) {
  core::Material w = wall.emod > 0.0 ? wall : solid;
  w.name = "wall";
  w.is_wall = true;
  state.materials = {solid, w};
  state.laws.build(state.materials, {});
  state.skin = 1e-3;
  state.gravity = Vec3::Zero();
}

std::size_t Scenario::add_sphere(const Vec3& x, double radius, const Vec3& v) {
  const double mass = state.materials[0].density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const std::size_t b = state.bodies.append(static_cast<core::Gid>(state.bodies.size() + 1), x, mass,
                                            Vec3::Constant(0.4 * mass * radius * radius), radius,
                                            core::kSphereTemplate, 0);
  state.bodies.v[b] = v;
  state.bodies.n_owned = state.bodies.size();
  return b;
}

int Scenario::add_template(core::ClumpTemplate t) {
  state.templates.push_back(std::move(t));
  return static_cast<int>(state.templates.size()) - 1;
}

std::size_t Scenario::add_clump(int tmpl, const Vec3& x, double scale, const core::Quat& q,
                                const Vec3& v, const Vec3& w) {
  const core::BodyMass m = core::body_mass(state.templates[tmpl], state.materials[0].density, scale);
  const std::size_t b = state.bodies.append(static_cast<core::Gid>(state.bodies.size() + 1), x,
                                            m.mass, m.inertia, scale, tmpl, 0);
  state.bodies.q[b] = q.normalized();
  state.bodies.v[b] = v;
  state.bodies.w[b] = w;
  core::sync_angular_momentum(state.bodies, b);
  state.bodies.n_owned = state.bodies.size();
  return b;
}

core::Wall& Scenario::push_wall(core::Wall w) {
  w.material = 1;  // the wall material made by the constructor
  w.mark_rebuild();
  state.walls.push_back(std::move(w));
  return state.walls.back();
}

core::Wall& Scenario::add_plane(const Vec3& point, const Vec3& normal) {
  core::Wall w;
  w.name = "plane" + std::to_string(state.walls.size());
  w.kind = core::WallKind::kPlane;
  w.origin = point;
  w.normal = normal.normalized();
  return push_wall(std::move(w));
}

core::Wall& Scenario::add_mesh_wall(const std::vector<std::array<Vec3, 3>>& triangles,
                                    const std::string& name) {
  core::Wall w;
  w.name = name;
  w.kind = core::WallKind::kMesh;
  w.mesh = std::make_shared<const core::TriMesh>(core::build_tri_mesh(triangles, name));
  return push_wall(std::move(w));
}

core::Wall& Scenario::add_cylinder(const Vec3& point, const Vec3& axis, double radius,
                                   bool inside) {
  core::Wall w;
  w.name = "cylinder" + std::to_string(state.walls.size());
  w.kind = core::WallKind::kCylinder;
  w.origin = point;
  w.normal = axis.normalized();
  w.radius = radius;
  w.inside = inside;
  return push_wall(std::move(w));
}

void Scenario::set_dt(double dt) {
  state.dt_control.automatic = false;
  state.dt_control.fixed_dt = dt;
  state.dt = dt;
}

void Scenario::start() { core::rebuild(state, halo, collectives); }

void Scenario::step(int n) {
  for (int k = 0; k < n; ++k) core::advance(state, halo, collectives, timers);
}

std::size_t Scenario::index_of(core::Gid gid) const {
  for (std::size_t b = 0; b < state.bodies.size(); ++b)
    if (state.bodies.gid[b] == gid) return b;
  return state.bodies.size();
}

}  // namespace dem::testing
