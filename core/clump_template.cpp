#include "core/clump_template.hpp"

#include <numbers>

namespace dem::core {

ClumpTemplate sphere_template() {
  ClumpTemplate t;
  t.name = "sphere";
  t.pebble_pos = {Vec3::Zero()};
  t.pebble_radius = {1.0};
  t.volume = 4.0 / 3.0 * std::numbers::pi;
  const double i = 0.4 * t.volume;  // 2/5 m r^2 with m = V for unit density
  t.inertia = Vec3(i, i, i);
  t.bounding_radius = 1.0;
  return t;
}

BodyMass body_mass(const ClumpTemplate& t, double density, double scale) {
  const double s3 = scale * scale * scale;
  return {density * s3 * t.volume, density * s3 * scale * scale * t.inertia};
}

}  // namespace dem::core
