// Explicit integration of translation and rotation: PFC's central-difference (leapfrog) scheme
// with velocities half a step out of phase (MODELS.md c.3), PFC local damping (MODELS.md a.5),
// fixed degrees of freedom (their velocity is held at its prescribed value) and a time step that
// may change at a rebuild:
//   v^{n+1/2} = v^{n-1/2} + (dt_{n-1} + dt_n)/2 * (F^n + F_d) / m,   x^{n+1} = x^n + dt_n v^{n+1/2}
//   F_d,i = -alpha |F_i| sign(v_i^{n-1/2})  (and likewise for each moment component)
// Rotation of spheres (isotropic inertia): omega += dt_v M / I, q^{n+1} = exp(dt omega / 2) q^n.
// Clumps with a full inertia tensor are integrated by the clump issue's scheme (DESIGN.md).
#pragma once
#include "core/state.hpp"

namespace dem::core {

void integrate(State& state);
// Rotation quaternion of the rotation vector theta (|theta| = angle): [cos(a/2), sin(a/2) e].
Quat rotation_quaternion(const Vec3& theta);

}  // namespace dem::core
