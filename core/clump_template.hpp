// Clump template: pebble centres and radii in the principal body frame for unit scale, with the
// unit-density, unit-scale volume and principal inertia (MODELS.md c.1). Replicated on every rank.
// Template 0 is the sphere: one pebble of radius 1 at the origin. A body of scale s and density rho
// made from a template has mass rho s^3 V and inertia rho s^5 I_unit.
#pragma once
#include <string>
#include <vector>

#include "core/types.hpp"

namespace dem::core {

struct ClumpTemplate {
  std::string name;
  std::vector<Vec3> pebble_pos;
  std::vector<double> pebble_radius;
  double volume = 0.0;
  Vec3 inertia = Vec3::Zero();  // principal moments for unit density and unit scale
  double bounding_radius = 0.0;  // max |p| + r over pebbles, unit scale
  int size() const { return static_cast<int>(pebble_pos.size()); }
};

inline constexpr int kSphereTemplate = 0;

ClumpTemplate sphere_template();

// Mass rho s^3 V and principal inertia rho s^5 I_unit of a body made from t (MODELS.md c.1).
struct BodyMass {
  double mass;
  Vec3 inertia;
};
BodyMass body_mass(const ClumpTemplate& t, double density, double scale);

// The pose of a body of template t (scale s) whose pebble centres are the given world points, in
// pebble order: least-squares rotation (Kabsch 1976, SVD of the cross-covariance, proper
// rotation), centre x = mean(points) - A(q) s mean(template pebbles); residual = the largest
// distance between a fitted pebble centre and its point.
struct RigidFit {
  Vec3 x = Vec3::Zero();
  Quat q = Quat::Identity();
  double residual = 0.0;
};
RigidFit fit_rigid(const ClumpTemplate& t, double scale, const std::vector<Vec3>& points);

}  // namespace dem::core
