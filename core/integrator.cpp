#include "core/integrator.hpp"

#include <cmath>

namespace dem::core {

namespace {

// PFC local damping of one component (MODELS.md a.5): f - alpha |f| sign(v), sign(0) = 0.
// Branch-free: the sign of a velocity is unpredictable, and a times +-1 or 0 is exact, so this
// has the bits of choosing f - a, f + a or f.
inline double damped(double f, double v, double alpha) {
  const double a = alpha * std::fabs(f);
  const double sign = static_cast<double>((v > 0.0) - (v < 0.0));
  return f - a * sign;
}

inline Quat normalised(const Quat& q) {
  Quat out = q;
  out.coeffs() *= 1.0 / std::sqrt(q.squaredNorm());
  return out;
}

// Rotation of a clump by the angular-momentum leapfrog (header comment; MODELS.md c.3). The
// half-step orientation is a product of unit quaternions and is used without renormalising.
void rotate_clump(BodyStore& bd, std::size_t b, const Vec3& moment, double dt, double dt_prev,
                  double dt_v) {
  const Vec3 inv_inertia = bd.inertia[b].cwiseInverse();
  const std::uint8_t dof = bd.dof[b];
  const Quat q = bd.q[b];
  const Vec3 l_now = bd.angmom[b] + 0.5 * dt_prev * moment;
  const Vec3 w_now = apply_world_scaling(q, inv_inertia, l_now);
  const Quat q_half = rotation_quaternion(0.5 * dt * w_now) * q;
  Vec3 l_next = bd.angmom[b] + dt_v * moment;
  Vec3 w_next = apply_world_scaling(q_half, inv_inertia, l_next);
  if (dof & kFixRotation) {
    for (int c = 0; c < 3; ++c)
      if (dof & (kFixWx << c)) w_next[c] = bd.w[b][c];
    l_next = apply_world_inertia(q_half, bd.inertia[b], w_next);
  }
  bd.angmom[b] = l_next;
  bd.w[b] = w_next;
  bd.q[b] = normalised(rotation_quaternion(dt * w_next) * q);
}

// The free components of v and omega (and with them the angular momentum) go to zero; fixed ones
// keep their prescribed values.
void zero_free_velocities(BodyStore& bd, std::size_t b) {
  const std::uint8_t dof = bd.dof[b];
  for (int c = 0; c < 3; ++c) {
    if (!(dof & (kFixVx << c))) bd.v[b][c] = 0.0;
    if (!(dof & (kFixWx << c))) bd.w[b][c] = 0.0;
  }
  if (bd.tmpl[b] != kSphereTemplate) sync_angular_momentum(bd, b);
}

}  // namespace

Vec3 apply_world_inertia(const Quat& q, const Vec3& principal, const Vec3& v) {
  return apply_world_scaling(q, principal, v);
}

Vec3 apply_world_inverse_inertia(const Quat& q, const Vec3& principal, const Vec3& v) {
  return apply_world_scaling(q, principal.cwiseInverse(), v);
}

void bring_to_rest(BodyStore& bd) {
  for (std::size_t b = 0; b < bd.n_owned; ++b) zero_free_velocities(bd, b);
}

void sync_angular_momentum(BodyStore& bd, std::size_t b) {
  bd.angmom[b] = apply_world_inertia(bd.q[b], bd.inertia[b], bd.w[b]);
}

void integrate(State& s) {
  BodyStore& bd = s.bodies;
  const double dt = s.dt;
  const double dt_v = 0.5 * (s.dt_prev + s.dt);
  std::vector<double> alpha_of(s.materials.size());
  for (std::size_t m = 0; m < s.materials.size(); ++m)
    alpha_of[m] = s.local_damping_override >= 0.0 ? s.local_damping_override
                                                 : s.materials[m].local_damping;
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    // State::quench: each step starts from rest, v^{n+1/2} = dt F / m. The velocity of the move
    // stays until the next step's forces, so the incremental springs (bonds, shear) see the move.
    if (s.quench) zero_free_velocities(bd, b);
    const double alpha = alpha_of[bd.material[b]];
    const std::uint8_t dof = bd.dof[b];
    const double kick = dt_v / bd.mass[b];
    Vec3& v = bd.v[b];
    Vec3& w = bd.w[b];
    // Undamped (alpha = 0, the peers' benchmarks), the force as it is: no sign tests.
    const bool damping = alpha != 0.0;
    for (int c = 0; c < 3; ++c)
      if (!(dof & (kFixVx << c)))
        v[c] += kick * (damping ? damped(bd.f[b][c], v[c], alpha) : bd.f[b][c]);
    bd.x[b] += dt * v;
    // Local damping of the moment uses omega^{n-1/2} componentwise, world frame, as PFC.
    const Vec3& t = bd.t[b];
    const Vec3 moment = damping ? Vec3(damped(t[0], w[0], alpha), damped(t[1], w[1], alpha),
                                       damped(t[2], w[2], alpha))
                                : t;
    if (bd.tmpl[b] != kSphereTemplate) {
      rotate_clump(bd, b, moment, dt, s.dt_prev, dt_v);
    } else {
      const double spin_kick = dt_v / bd.inertia[b][0];
      for (int c = 0; c < 3; ++c)
        if (!(dof & (kFixWx << c))) w[c] += spin_kick * moment[c];
    }
  }
  // The spheres' orientations in a loop of their own: each is a long chain of dependent
  // operations, and short iterations let the processor overlap several of them.
  if (s.track_sphere_orientation)
    for (std::size_t b = 0; b < bd.n_owned; ++b) {
      const Vec3& w = bd.w[b];
      if (bd.tmpl[b] == kSphereTemplate && (w[0] != 0.0 || w[1] != 0.0 || w[2] != 0.0))
        bd.q[b] = normalised(rotation_quaternion(dt * w) * bd.q[b]);
    }
}

}  // namespace dem::core
