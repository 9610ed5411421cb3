// Servo-controlled walls (MODELS.md d.1, the classic PFC servo): each step the wall's velocity is
// set from the stress it measures, so that it holds a target normal stress on the sample.
//   sigma = (sum over the wall's touches of the normal contact force) / A     (compression +)
//   u = G (sigma - sigma_target),   G = alpha A / (sum k_n  dt),   |u| <= v_max
// u > 0 moves the wall away from the sample (a plane along -normal; an inside cylinder outwards,
// its radius grows). Without contacts the wall approaches at v_max. The sums are the exactly
// reduced wall reactions (core::reduce_wall_reactions), so the servo has the same bits on any
// rank count. The loaded area A is fixed, or follows other walls: a plane capping a cylinder
// (A = pi R^2), or a cylinder between two planes (A = 2 pi R H, H their distance along the axis),
// or a fixed area that shrinks as a shear box half slides (A = L (B - d), paper eqs 5-6). A mesh
// wall (a bounded platen) is driven along a given push direction.
#pragma once
#include <vector>

#include "core/walls.hpp"

namespace dem::core {

struct WallServo {
  bool active = false;
  double target_stress = 0.0;  // Pa, compression positive
  double gain_factor = 0.5;    // alpha in (0, 1]
  double max_velocity = 0.0;   // m/s, > 0
  double area = 0.0;           // m^2, fixed when > 0
  int area_of_cylinder = -1;   // a plane: A = pi R^2 of this cylinder wall
  int height_lo = -1, height_hi = -1;  // a cylinder: A = 2 pi R H between these plane walls
  // A shear box (paper eqs 5-6): A = area - shrink_length |x_w - x_w0|, x_w the reference point
  // of wall shrink_wall (the moving half) and x_w0 where it started.
  int shrink_wall = -1;
  double shrink_length = 0.0;
  Vec3 shrink_origin0 = Vec3::Zero();
  // A mesh wall moves along -push_direction when u > 0 (push_direction: into the sample).
  Vec3 push_direction = Vec3::Zero();
};

// The loaded area of wall w under its servo (m^2).
double servo_area(const std::vector<Wall>& walls, const std::vector<WallServo>& servos, int w);
// Sets the velocity (plane) or radial velocity (cylinder) of every wall whose servo is active,
// from this step's reduced reactions (the stress it acts on is normal_force / servo_area).
void apply_servos(std::vector<Wall>& walls, const std::vector<WallServo>& servos, double dt);

}  // namespace dem::core
