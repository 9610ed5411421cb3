#include "core/servo.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dem::core {

double servo_area(const std::vector<Wall>& walls, const std::vector<WallServo>& servos, int w) {
  const WallServo& s = servos[w];
  if (s.area > 0.0) {
    if (s.shrink_wall < 0) return s.area;
    const double slid = (walls[s.shrink_wall].origin - s.shrink_origin0).norm();
    return std::max(s.area - s.shrink_length * slid, 1e-3 * s.area);  // never zero
  }
  if (s.area_of_cylinder >= 0) {
    const double r = walls[s.area_of_cylinder].radius;
    return std::numbers::pi * r * r;
  }
  const Wall& c = walls[w];
  const double h = std::fabs((walls[s.height_hi].origin - walls[s.height_lo].origin).dot(c.normal));
  return 2.0 * std::numbers::pi * c.radius * h;
}

void apply_servos(std::vector<Wall>& walls, const std::vector<WallServo>& servos, double dt) {
  for (std::size_t w = 0; w < walls.size() && w < servos.size(); ++w) {
    const WallServo& s = servos[w];
    if (!s.active) continue;
    Wall& wall = walls[w];
    const double area = servo_area(walls, servos, static_cast<int>(w));
    const double stress = wall.normal_force / area;
    double u = -s.max_velocity;  // no contact yet: approach
    if (wall.contact_stiffness > 0.0) {
      const double gain = s.gain_factor * area / (wall.contact_stiffness * dt);
      u = std::clamp(gain * (stress - s.target_stress), -s.max_velocity, s.max_velocity);
    }
    if (wall.kind == WallKind::kCylinder) {
      wall.radial_velocity = wall.inside ? u : -u;
    } else if (wall.kind == WallKind::kMesh) {
      wall.velocity = -u * s.push_direction;
    } else {
      wall.velocity = -u * wall.normal;
    }
  }
}

}  // namespace dem::core
