// Rigid clumps with a full inertia tensor (MODELS.md c.2-c.3): torque-free rotation keeps the
// angular momentum and the energy, the intermediate axis is unstable (tennis-racket effect), a
// dumbbell hitting a wall takes the rigid-body impulse of the linear model, and a clump dropped on
// a plane comes to rest on a face.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "core/integrator.hpp"
#include "support/scenario.hpp"

namespace {

using dem::core::ClumpTemplate;
using dem::core::Quat;
using dem::core::Vec3;
using dem::testing::Scenario;
using dem::testing::test_material;

// A template with the given pebbles and the given unit-density mass properties.
ClumpTemplate hand_template(std::vector<Vec3> pos, std::vector<double> radius, double volume,
                            const Vec3& inertia) {
  ClumpTemplate t;
  t.name = "hand";
  t.pebble_pos = std::move(pos);
  t.pebble_radius = std::move(radius);
  t.volume = volume;
  t.inertia = inertia;
  for (std::size_t k = 0; k < t.pebble_pos.size(); ++k)
    t.bounding_radius = std::max(t.bounding_radius, t.pebble_pos[k].norm() + t.pebble_radius[k]);
  return t;
}

Quat some_orientation() {
  return (Eigen::AngleAxisd(0.7, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.4, Vec3::UnitY()) *
          Eigen::AngleAxisd(1.1, Vec3::UnitX()));
}

// Body-frame angular velocity.
Vec3 body_omega(const Scenario& s, std::size_t b) {
  return s.state.bodies.q[b].conjugate() * s.state.bodies.w[b];
}

double rotational_energy(const Scenario& s, std::size_t b) {
  const auto& bd = s.state.bodies;
  const Vec3 w = dem::core::apply_world_inverse_inertia(bd.q[b], bd.inertia[b], bd.angmom[b]);
  return 0.5 * bd.angmom[b].dot(w);
}

// One free body with principal moments (1, 2, 3) x density, no walls, no gravity.
Scenario free_body(const Vec3& omega_body, std::size_t* b) {
  Scenario s(test_material(1e7, 1.5, 0.0, 1.0));
  const int t = s.add_template(hand_template({Vec3::Zero()}, {0.1}, 1.0, Vec3(1.0, 2.0, 3.0)));
  const Quat q = some_orientation();
  *b = s.add_clump(t, Vec3::Zero(), 1.0, q, Vec3::Zero(), q * omega_body);
  s.set_dt(1e-4);
  s.start();
  return s;
}

}  // namespace

TEST_CASE("a torque-free asymmetric clump keeps L exactly and its energy to 1e-6 over 1e5 steps",
          "[clump][rotation]") {
  std::size_t b = 0;
  Scenario s = free_body(Vec3(3.0, 0.5, 2.0), &b);  // |omega| dt ~ 4e-4 rad per step
  const Vec3 l0 = s.state.bodies.angmom[b];
  const double e0 = rotational_energy(s, b);
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    s.step(1000);
    worst = std::max(worst, std::fabs(rotational_energy(s, b) - e0) / e0);
    REQUIRE((s.state.bodies.angmom[b] - l0).norm() == 0.0);
  }
  CHECK(worst < 1e-6);
  // The body did turn a lot (the test is not trivial): the body-frame omega moved.
  CHECK((body_omega(s, b) - Vec3(3.0, 0.5, 2.0)).norm() > 0.1);
  // omega is I_world^-1 L at every step
  const auto& bd = s.state.bodies;
  CHECK((dem::core::apply_world_inertia(bd.q[b], bd.inertia[b], bd.w[b]) - l0).norm() <
        1e-3 * l0.norm());
}

TEST_CASE("rotation about the intermediate axis flips, about the major and minor axes it stays",
          "[clump][rotation]") {
  const double eps = 1e-3, spin = 10.0;
  for (int axis = 0; axis < 3; ++axis) {
    INFO("axis " << axis);
    Vec3 omega = Vec3::Constant(eps);
    omega[axis] = spin;
    std::size_t b = 0;
    Scenario s = free_body(omega, &b);
    double lowest = spin;  // least body-frame component along the spin axis over 5 s
    for (int k = 0; k < 500; ++k) {
      s.step(100);
      lowest = std::min(lowest, body_omega(s, b)[axis]);
    }
    if (axis == 1) {
      CHECK(lowest < -0.9 * spin);  // turned over
    } else {
      CHECK(lowest > 0.999 * spin);
    }
  }
}

TEST_CASE("a dumbbell hitting a wall with one pebble takes the rigid-body impulse",
          "[clump][impact]") {
  // Two pebbles r at +-a on the body x axis, tilted by theta about y: the pebble at +a is lower
  // and hits the frictionless floor z = 0 at v0. Lever of the vertical contact force about the
  // centre: d = a cos(theta). Elastic (undamped linear spring): J = 2 m_eff v0 with
  // 1 / m_eff = 1/m + d^2 / I_perp; then v_z = -v0 + J/m and omega_y = -d J / I_perp.
  const double r = 0.01, a = 0.02, theta = 0.5, v0 = 0.5, rho = 2650.0;
  const double v1 = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double i_axis = 2.0 * 0.4 * v1 * r * r, i_perp = 2.0 * (0.4 * v1 * r * r + v1 * a * a);
  Scenario s(test_material(5e8, 1.5, 0.0, rho));
  const int t = s.add_template(hand_template({Vec3(-a, 0, 0), Vec3(a, 0, 0)}, {r, r}, 2.0 * v1,
                                             Vec3(i_axis, i_perp, i_perp)));
  const Quat q(Eigen::AngleAxisd(theta, Vec3::UnitY()));  // (a,0,0) -> (a cos, 0, -a sin)
  const double z = a * std::sin(theta) + r + 1e-5;
  const std::size_t b = s.add_clump(t, Vec3(0, 0, z), 1.0, q, Vec3(0, 0, -v0));
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  s.start();
  const double m = rho * 2.0 * v1, d = a * std::cos(theta);
  const double m_eff = 1.0 / (1.0 / m + d * d / (rho * i_perp));
  const double j = 2.0 * m_eff * v0;
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    s.step();
    const bool touching = s.state.wall_contacts.size() > 0 && s.state.bodies.f[s.index_of(1)].norm() > 0.0;
    if (touching) touched = true;
    if (touched && !touching) break;
  }
  REQUIRE(touched);
  const std::size_t i = s.index_of(1);
  (void)b;
  CHECK(s.state.bodies.v[i].z() == Approx(-v0 + j / m).epsilon(0.01));
  CHECK(s.state.bodies.w[i].y() == Approx(-d * j / (rho * i_perp)).epsilon(0.01));
  CHECK(std::fabs(s.state.bodies.v[i].x()) < 1e-12);  // frictionless: no horizontal impulse
}

TEST_CASE("a box-shaped clump dropped on a plane comes to rest on a face", "[clump][rest]") {
  // Eight pebbles at the corners of a 2a x 2b x 2c box; mass properties of the solid box of the
  // pebble hull (any consistent positive inertia will do for the rest state).
  const double a = 0.03, b = 0.02, c = 0.01, r = 0.008;
  std::vector<Vec3> corners;
  for (int k = 0; k < 8; ++k)
    corners.push_back(Vec3((k & 1 ? a : -a), (k & 2 ? b : -b), (k & 4 ? c : -c)));
  const double ex = 2 * (a + r), ey = 2 * (b + r), ez = 2 * (c + r), vol = ex * ey * ez;
  const Vec3 inertia = vol / 12.0 * Vec3(ey * ey + ez * ez, ex * ex + ez * ez, ex * ex + ey * ey);
  dem::core::Material mat = test_material(2e7, 1.5, 0.5);
  mat.local_damping = 0.7;
  Scenario s(mat);
  const int t = s.add_template(hand_template(corners, std::vector<double>(8, r), vol, inertia));
  s.add_clump(t, Vec3(0, 0, 0.08), 1.0, some_orientation());
  s.add_plane(Vec3::Zero(), Vec3::UnitZ());
  s.state.gravity = Vec3(0, 0, -9.81);
  s.start();
  double ke = 0.0;
  for (int k = 0; k < 400; ++k) {
    s.step(100);
    const auto& bd = s.state.bodies;
    ke = 0.5 * bd.mass[0] * bd.v[0].squaredNorm() + 0.5 * bd.w[0].dot(bd.angmom[0]);
  }
  const auto& bd = s.state.bodies;
  const double mg = bd.mass[0] * 9.81;
  CHECK(ke < 1e-9 * mg * 0.01);  // at rest
  // Resting on a face: one principal axis vertical, four pebbles on the floor, the centre at the
  // half-size of that axis plus the pebble radius above it (less the small overlap).
  const dem::core::Mat3 rot = bd.q[0].toRotationMatrix();
  int vertical = -1;
  for (int k = 0; k < 3; ++k)
    if (std::fabs(rot(2, k)) > 1.0 - 1e-6) vertical = k;
  REQUIRE(vertical >= 0);
  int on_floor = 0;
  for (std::size_t p = 0; p < s.state.pebbles.n_owned; ++p)
    on_floor += s.state.pebbles.x[p].z() < s.state.pebbles.r[p];
  CHECK(on_floor == 4);
  const double half[3] = {a, b, c};
  CHECK(bd.x[0].z() == Approx(half[vertical] + r).epsilon(0.01));
  CHECK(s.state.walls[0].force.z() == Approx(-mg).epsilon(1e-6));
}
