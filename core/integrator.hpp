// Explicit integration of translation and rotation: PFC's central-difference (leapfrog) scheme
// with velocities half a step out of phase (MODELS.md c.3), PFC local damping (MODELS.md a.5),
// fixed degrees of freedom (their velocity is held at its prescribed value) and a time step that
// may change at a rebuild:
//   v^{n+1/2} = v^{n-1/2} + (dt_{n-1} + dt_n)/2 * (F^n + F_d) / m,   x^{n+1} = x^n + dt_n v^{n+1/2}
//   F_d,i = -alpha |F_i| sign(v_i^{n-1/2})  (and likewise for each moment component)
// Rotation of spheres (isotropic inertia): omega += dt_v M / I, q^{n+1} = exp(dt omega / 2) q^n.
// Rotation of clumps (full inertia, principal frame): the angular-momentum leapfrog of MODELS.md
// c.3 (Fincham): L^n = L^{n-1/2} + dt_{n-1}/2 M, omega^n = A I^-1 A^T L^n,
// q^{n+1/2} = exp(dt/4 omega^n) q^n, L^{n+1/2} = L^{n-1/2} + dt_v M,
// omega^{n+1/2} = A(q^{n+1/2}) I^-1 A^T L^{n+1/2}, q^{n+1} = exp(dt/2 omega^{n+1/2}) q^n. It
// keeps L exactly without torque and needs no gyroscopic term; fixed rotation components hold
// omega and L follows.
#pragma once
#include <cmath>

#include "core/state.hpp"

namespace dem::core {

void integrate(State& state);

// A diag(f) A^T v for the rotation A of q (body -> world): a body-frame diagonal tensor applied
// in the world frame; with f = I or 1/I the world inertia (or its inverse) of a body with
// principal moments I.
// Inline: the clump rotation calls it twice per body and step.
inline Vec3 apply_world_scaling(const Quat& q, const Vec3& factors, const Vec3& v) {
  return q * (q.conjugate() * v).cwiseProduct(factors);
}
Vec3 apply_world_inertia(const Quat& q, const Vec3& principal, const Vec3& v);
Vec3 apply_world_inverse_inertia(const Quat& q, const Vec3& principal, const Vec3& v);
// Zeroes the free velocity and spin components of the owned bodies (fixed ones keep their
// prescribed values): the end of a quenched stage (State::quench).
void bring_to_rest(BodyStore& bodies);
// angmom[b] = I_world w[b]: call after setting w of a body by hand.
void sync_angular_momentum(BodyStore& bodies, std::size_t b);

// Rotation quaternion of the rotation vector theta (|theta| = angle): [cos(a/2), sin(a/2) e].
inline Quat rotation_quaternion(const Vec3& theta) {
  const double a2 = theta.squaredNorm();  // angle^2
  double c, s_over_a;                     // cos(a/2), sin(a/2)/a
  if (a2 < 1e-4) {
    // Taylor series to the a^6 term: below a = 1e-2 the truncation error is < 1e-20, far under
    // round-off, and it avoids sin/cos/sqrt in the common case of small rotations per step.
    const double h2 = 0.25 * a2;
    c = 1.0 - h2 * (0.5 - h2 * (1.0 / 24.0 - h2 / 720.0));
    s_over_a = 0.5 * (1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 / 5040.0)));
  } else {
    const double a = std::sqrt(a2);
    c = std::cos(0.5 * a);
    s_over_a = std::sin(0.5 * a) / a;
  }
  return Quat(c, s_over_a * theta.x(), s_over_a * theta.y(), s_over_a * theta.z());
}

}  // namespace dem::core
