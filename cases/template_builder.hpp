// Clump templates of a case ([[templates]], docs/CONFIG.md): pebbles given in the config, or
// bubble-packed (core/bubble_pack) into a mesh file or into a generated angular particle
// (core/particle_shape); mass properties (core/mass_properties) of the mesh polyhedron (PFC
// surfcalculate) or of the pebble union (PFC pebcalculate), optionally with the density scaled
// so that the clump weighs what the mesh volume weighs. The pebbles are stored in the principal
// frame of those mass properties (MODELS.md c.1). Every rank builds the same templates from the
// same input (all steps are deterministic).
#pragma once
#include <string>
#include <vector>

#include "core/clump_template.hpp"
#include "io/case_config.hpp"

namespace dem::cases {

// What a template is and how well its pebbles fit its surface, for summary.json (template units).
struct TemplateReport {
  std::string name, source, mass_from;
  int pebbles = 0;
  double mass_volume = 0.0;   // the V of mass = rho s^3 V
  double union_volume = 0.0;  // of the pebbles (exact integration)
  double mesh_volume = 0.0;   // 0 without a mesh
  double max_surface_deviation = 0.0, max_surface_deviation_relative = 0.0;  // mesh vs union
  core::Vec3 principal_inertia = core::Vec3::Zero();  // unit density
  double bounding_radius = 0.0;
  double seconds = 0.0;
};

core::ClumpTemplate build_template(const io::TemplateConfig& config, TemplateReport* report);

}  // namespace dem::cases
