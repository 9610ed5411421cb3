// PFC local damping (MODELS.md a.5): each component of the force and the moment is reduced by
// alpha |f| against the sign of that component of the velocity (sign(0) = 0), before the kick.
// A free sphere with an applied force and moment, moving +x, -y and not at all in z: one step
// gives the three cases bit for bit.
#include <catch2/catch.hpp>

#include <cmath>

#include "support/scenario.hpp"

using dem::core::Vec3;

TEST_CASE("local damping opposes each velocity component, none where it is zero",
          "[unit][integrator]") {
  auto mat = dem::testing::test_material(1e7, 1.5, 0.3);
  const double alpha = 0.4;
  mat.local_damping = alpha;
  dem::testing::Scenario s(mat);
  s.state.gravity = Vec3::Zero();
  const Vec3 v0(0.2, -0.3, 0.0), w0(-1.0, 0.0, 2.0);
  const std::size_t b = s.add_sphere(Vec3(0, 0, 0), 0.01, v0);
  auto& bd = s.state.bodies;
  bd.w[b] = w0;
  const Vec3 f(0.5, 0.5, -0.7), t(1e-4, -2e-4, -3e-4);
  bd.f_applied[b] = f;
  bd.t_applied[b] = t;
  s.set_dt(1e-4);
  s.start();
  s.step(1);
  const std::size_t i = s.index_of(bd.gid[b]);
  const double kick = 1e-4 / bd.mass[i], spin_kick = 1e-4 / bd.inertia[i][0];
  auto a = [&](double x) { return alpha * std::fabs(x); };
  // v_x > 0: f - a; v_y < 0: f + a; v_z = 0: f undamped.
  CHECK(bd.v[i][0] == v0[0] + kick * (f[0] - a(f[0])));
  CHECK(bd.v[i][1] == v0[1] + kick * (f[1] + a(f[1])));
  CHECK(bd.v[i][2] == v0[2] + kick * f[2]);
  // The moment against omega^{n-1/2}, componentwise: w_x < 0, w_y = 0, w_z > 0.
  CHECK(bd.w[i][0] == w0[0] + spin_kick * (t[0] + a(t[0])));
  CHECK(bd.w[i][1] == w0[1] + spin_kick * t[1]);
  CHECK(bd.w[i][2] == w0[2] + spin_kick * (t[2] - a(t[2])));
}
