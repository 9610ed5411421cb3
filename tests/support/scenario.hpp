// Small hand-made states for the unit tests: spheres and walls of one material, advanced with the
// production time step (core::advance) through single-process collectives.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/advance.hpp"
#include "core/state.hpp"
#include "support/local_collectives.hpp"

namespace dem::testing {

struct Scenario {
  core::State state;
  LocalCollectives collectives;
  LocalHalo halo;
  core::StageTimers timers;

  // One solid material (index 0) and one wall material (index 1) with the same contact law.
  explicit Scenario(const core::Material& solid, const core::Material& wall = {});
  std::size_t add_sphere(const core::Vec3& x, double radius, const core::Vec3& v = core::Vec3::Zero());
  // A template (returns its id) and a rigid body made from it: centre of mass x, orientation q
  // (principal frame -> world), scale s; mass and inertia from the template (core::body_mass).
  int add_template(core::ClumpTemplate t);
  std::size_t add_clump(int tmpl, const core::Vec3& x, double scale,
                        const core::Quat& q = core::Quat::Identity(),
                        const core::Vec3& v = core::Vec3::Zero(),
                        const core::Vec3& w = core::Vec3::Zero());
  core::Wall& add_plane(const core::Vec3& point, const core::Vec3& normal);
  // A triangle-mesh wall (core::build_tri_mesh of the soup), vertices in world coordinates.
  core::Wall& add_mesh_wall(const std::vector<std::array<core::Vec3, 3>>& triangles,
                            const std::string& name = "mesh");
  // An unbounded cylinder wall around the axis through point; inside: spheres within it.
  core::Wall& add_cylinder(const core::Vec3& point, const core::Vec3& axis, double radius,
                           bool inside);
  void set_dt(double dt);
  void start();  // first neighbour build; call after adding bodies and walls
  void step(int n = 1);
  std::size_t index_of(core::Gid gid) const;  // bodies are reordered at rebuilds

 private:
  core::Wall& push_wall(core::Wall w);  // material, rebuild mark, append
};

core::Material test_material(double emod, double kratio, double friction, double density = 2650.0);
// test_material(2e7, 1.5, 0.5) with normal and shear dashpots (0.2, 0.1): every term of the law.
core::Material damped_test_material();
// A straight clump of equal spheres of radius r centred at x = offsets along the body x axis, with
// the given principal moments (per unit density); volume the spheres' sum.
core::ClumpTemplate rod_template(const std::string& name, const std::vector<double>& offsets,
                                 double r, const core::Vec3& inertia);

}  // namespace dem::testing
