#include "core/integrator.hpp"

#include <cmath>

namespace dem::core {

namespace {
inline double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
}  // namespace

Quat rotation_quaternion(const Vec3& theta) {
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

void integrate(State& s) {
  BodyStore& bd = s.bodies;
  const double dt = s.dt;
  const double dt_v = 0.5 * (s.dt_prev + s.dt);
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const double alpha =
        s.local_damping_override >= 0.0 ? s.local_damping_override : s.materials[bd.material[b]].local_damping;
    const std::uint8_t dof = bd.dof[b];
    const double inv_m = 1.0 / bd.mass[b];
    for (int c = 0; c < 3; ++c) {
      if (dof & (kFixVx << c)) continue;
      double f = bd.f[b][c];
      if (alpha > 0.0) f -= alpha * std::fabs(f) * sign_of(bd.v[b][c]);
      bd.v[b][c] += dt_v * f * inv_m;
    }
    bd.x[b] += dt * bd.v[b];
    DEM_ASSERT(bd.tmpl[b] == kSphereTemplate);
    const double inv_i = 1.0 / bd.inertia[b][0];
    for (int c = 0; c < 3; ++c) {
      if (dof & (kFixWx << c)) continue;
      double m = bd.t[b][c];
      if (alpha > 0.0) m -= alpha * std::fabs(m) * sign_of(bd.w[b][c]);
      bd.w[b][c] += dt_v * m * inv_i;
    }
    if (bd.w[b].squaredNorm() > 0.0) {
      bd.q[b] = rotation_quaternion(dt * bd.w[b]) * bd.q[b];
      bd.q[b].normalize();
    }
  }
}

}  // namespace dem::core
