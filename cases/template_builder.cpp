#include "cases/template_builder.hpp"

#include <chrono>

#include "core/bubble_pack.hpp"
#include "core/errors.hpp"
#include "core/mass_properties.hpp"
#include "core/particle_shape.hpp"
#include "core/pebble_store.hpp"
#include "core/tri_mesh.hpp"
#include "io/mesh_reader.hpp"

namespace dem::cases {

using core::InputError;
using core::str;
using core::Vec3;

namespace {

// The surface of a mesh or angular template, welded and checked.
core::TriMesh template_surface(const io::TemplateConfig& c) {
  std::vector<std::array<Vec3, 3>> soup;
  std::string name;
  if (c.source == "mesh") {
    soup = io::read_triangle_mesh(c.mesh_file);
    for (auto& tri : soup)
      for (Vec3& v : tri) v *= c.mesh_scale;
    name = c.mesh_file;
  } else {
    core::AngularParticleParams p;
    p.elongation = c.elongation;
    p.flatness = c.flatness;
    p.facets = c.facets;
    p.cut_depth = c.cut_depth;
    p.subdivisions = c.subdivisions;
    p.seed = c.shape_seed;
    soup = core::angular_particle_soup(p);
    name = str(c.where, " (angular particle, shape_seed ", c.shape_seed, ")");
  }
  return core::build_tri_mesh(soup, name);
}

}  // namespace

core::ClumpTemplate build_template(const io::TemplateConfig& c, TemplateReport* report) {
  const auto start = std::chrono::steady_clock::now();
  TemplateReport r;
  r.name = c.name;
  r.source = c.source;
  r.mass_from = c.mass_from;
  std::vector<Vec3> centres;
  std::vector<double> radii;
  core::MassProperties mesh_mp;
  try {
    if (c.source == "pebbles") {
      centres = c.pebble_pos;
      radii = c.pebble_radius;
    } else {
      const core::TriMesh mesh = template_surface(c);
      core::BubblePackParams bp;
      bp.distance_deg = c.distance_deg;
      bp.ratio = c.ratio;
      bp.max_pebbles = c.max_pebbles;
      const core::BubblePackResult packed = core::bubble_pack(mesh, bp);
      centres = packed.centres;
      radii = packed.radii;
      mesh_mp = core::polyhedron_mass_properties(mesh);
      r.mesh_volume = mesh_mp.volume;
      r.max_surface_deviation = packed.max_surface_deviation;
      r.max_surface_deviation_relative = packed.max_surface_deviation_relative;
    }
    if (static_cast<int>(centres.size()) >= core::kMaxPebblesPerBody)
      throw InputError(str(centres.size(), " pebbles; a body holds at most ",
                           core::kMaxPebblesPerBody - 1, " (raise ratio or lower distance)"));
    const core::MassProperties union_mp =
        core::sphere_union_mass_properties(centres, radii, 1e-8, c.where);
    r.union_volume = union_mp.volume;
    core::MassProperties mp = c.mass_from == "mesh" ? mesh_mp : union_mp;
    if (c.mass_from == "given") {  // the pebbles are taken to be in the principal frame
      mp = core::MassProperties{};
      mp.volume = c.given_volume;
      mp.principal_moments = c.given_inertia;
      mp.method = "given";
    }
    if (c.density_scaling) {  // mass of the mesh volume, distributed as the pebbles are
      const double k = mesh_mp.volume / union_mp.volume;
      mp.volume *= k;
      mp.inertia *= k;
      core::set_principal_frame(mp);
    }
    core::to_principal_frame(mp, centres);
    core::ClumpTemplate t;
    t.name = c.name;
    t.pebble_pos = centres;
    t.pebble_radius = radii;
    t.volume = mp.volume;
    t.inertia = mp.principal_moments;
    for (std::size_t k = 0; k < centres.size(); ++k)
      t.bounding_radius = std::max(t.bounding_radius, centres[k].norm() + radii[k]);
    r.pebbles = t.size();
    r.mass_volume = t.volume;
    r.principal_inertia = t.inertia;
    r.bounding_radius = t.bounding_radius;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (report) *report = r;
    return t;
  } catch (const InputError& e) {
    throw InputError(str(c.where, ": template '", c.name, "': ", e.what()));
  }
}

}  // namespace dem::cases
