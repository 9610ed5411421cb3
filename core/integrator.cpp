#include "core/integrator.hpp"

#include <cmath>

namespace dem::core {

namespace {
inline double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
}  // namespace

void integrate(State& s) {
  BodyStore& bd = s.bodies;
  const double dt = s.dt;
  const double dt_v = 0.5 * (s.dt_prev + s.dt);
  std::vector<double> alpha_of(s.materials.size());
  for (std::size_t m = 0; m < s.materials.size(); ++m)
    alpha_of[m] = s.local_damping_override >= 0.0 ? s.local_damping_override
                                                 : s.materials[m].local_damping;
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    const double alpha = alpha_of[bd.material[b]];
    const std::uint8_t dof = bd.dof[b];
    const double kick = dt_v / bd.mass[b];
    DEM_ASSERT(bd.tmpl[b] == kSphereTemplate);
    const double spin_kick = dt_v / bd.inertia[b][0];
    Vec3& v = bd.v[b];
    Vec3& w = bd.w[b];
    for (int c = 0; c < 3; ++c) {
      // sign(0) = 0 (MODELS.md a.5), written without branches on the sign.
      const double f = bd.f[b][c] - alpha * std::fabs(bd.f[b][c]) * ((v[c] > 0.0) - (v[c] < 0.0));
      const double m = bd.t[b][c] - alpha * std::fabs(bd.t[b][c]) * ((w[c] > 0.0) - (w[c] < 0.0));
      if (!(dof & (kFixVx << c))) v[c] += kick * f;
      if (!(dof & (kFixWx << c))) w[c] += spin_kick * m;
    }
    bd.x[b] += dt * v;
    if (w[0] != 0.0 || w[1] != 0.0 || w[2] != 0.0) {
      Quat q = rotation_quaternion(dt * w) * bd.q[b];
      q.coeffs() *= 1.0 / std::sqrt(q.squaredNorm());
      bd.q[b] = q;
    }
  }
}

}  // namespace dem::core
