// Cylinder walls (inside and outside contact) through the production wall machinery: elastic
// rebound of an undamped, frictionless sphere, the radial contact normal, a sphere resting against
// the inside under sideways gravity, and the wall's reaction, equal and opposite to the contact
// force on the sphere (MODELS.md section 0: the normal points from the wall to the centre).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/linear_contact.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

namespace {

constexpr double kRadius = 0.005;   // sphere
constexpr double kCylinder = 0.05;  // cylinder radius

double sphere_mass() { return 2650.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3); }

Vec3 perpendicular_part(const Vec3& v, const Vec3& axis) { return v - v.dot(axis) * axis; }

struct BounceRecord {
  Vec3 v_before = Vec3::Zero(), v_after = Vec3::Zero();
  Vec3 x_before = Vec3::Zero(), x_after = Vec3::Zero();
  int contact_steps = 0;
  double worst_normal = 0.0;    // max |touch normal - expected radial normal|
  double worst_reaction = 0.0;  // max |wall force + contact force on the sphere| / |force|
};

// Runs until the sphere has touched the wall and left it again.
BounceRecord bounce(Scenario& s, const Vec3& axis_point, const Vec3& axis, bool inside) {
  BounceRecord rec;
  rec.v_before = s.state.bodies.v[0];
  rec.x_before = s.state.bodies.x[0];
  const double m = s.state.bodies.mass[0];
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    const Vec3 x_force = s.state.bodies.x[0];  // the position the step's forces are computed at
    s.step();
    const auto& wl = s.state.wall_contacts;
    int n_touch = 0;
    for (std::size_t e = 0; e < wl.size(); ++e) {
      for (int t = 0; t < wl.n_touch[e]; ++t) {
        ++n_touch;
        const Vec3 radial = perpendicular_part(x_force - axis_point, axis).normalized();
        const Vec3 expected = inside ? Vec3(-radial) : radial;
        const Vec3 n = wl.touch[e * dem::core::kMaxWallTouches + t].normal;
        rec.worst_normal = std::max(rec.worst_normal, (n - expected).norm());
      }
    }
    if (n_touch > 0) {
      touched = true;
      ++rec.contact_steps;
      const Vec3 on_sphere = s.state.bodies.f[0] - m * s.state.gravity;
      const Vec3 reaction = s.state.walls[0].force;
      rec.worst_reaction =
          std::max(rec.worst_reaction, (reaction + on_sphere).norm() / on_sphere.norm());
    } else if (touched) {
      break;
    }
  }
  rec.v_after = s.state.bodies.v[0];
  rec.x_after = s.state.bodies.x[0];
  return rec;
}

// Sphere at distance rho from the axis (through o, direction a) along the unit radial e.
Vec3 place(const Vec3& o, const Vec3& a, const Vec3& e, double s, double rho) {
  return o + s * a + rho * e;
}

}  // namespace

TEST_CASE("sphere bouncing radially on a cylinder wall reverses its radial speed", "[unit][wall]") {
  const Vec3 o(0.01, -0.02, 0.03), a = Vec3(1, 1, 1).normalized();
  const Vec3 e = Vec3(1, -1, 0).normalized();  // radial, perpendicular to a
  const double v_r = 0.3, v_axial = 0.1;
  const double m = sphere_mass();
  const double kn = dem::core::linear_kn_wall(1e8, kRadius);
  for (bool inside : {true, false}) {
    INFO((inside ? "inside" : "outside"));
    Scenario s(dem::testing::test_material(1e8, 1.5, 0.0));
    const double gap = 1e-4;
    const double rho = inside ? kCylinder - kRadius - gap : kCylinder + kRadius + gap;
    const Vec3 towards = inside ? e : Vec3(-e);  // towards the wall surface
    s.add_sphere(place(o, a, e, 0.02, rho), kRadius, v_r * towards + v_axial * a);
    s.add_cylinder(o, a, kCylinder, inside);
    s.set_dt(0.002 * std::sqrt(m / kn));
    s.start();
    const BounceRecord rec = bounce(s, o, a, inside);
    INFO("contact steps " << rec.contact_steps);
    REQUIRE(rec.contact_steps > 500);
    CHECK(rec.worst_normal < 1e-12);
    CHECK(rec.worst_reaction < 1e-12);
    const Vec3 perp = perpendicular_part(rec.v_after, a);
    CHECK((perp + v_r * towards).norm() < 1e-3 * v_r);            // radial velocity reversed
    CHECK(rec.v_after.dot(a) == Approx(v_axial).epsilon(1e-12));  // frictionless: axial kept
  }
}

// With an azimuthal velocity component the contact normal turns during the contact, but a
// frictionless force through the axis keeps the angular momentum about the axis, and an elastic
// one the speed: together, at the contact radius, the radial speed is reversed and the azimuthal
// one kept.
TEST_CASE(
    "frictionless oblique bounce inside a cylinder keeps the axial angular momentum and "
    "the speed",
    "[unit][wall]") {
  const Vec3 o(0.01, -0.02, 0.03), a = Vec3::UnitZ();
  const double m = sphere_mass();
  const double kn = dem::core::linear_kn_wall(1e8, kRadius);
  Scenario s(dem::testing::test_material(1e8, 1.5, 0.0));
  const double rho = kCylinder - kRadius - 1e-4;
  const Vec3 v0(0.3, 0.4, -0.1);  // radial (x) 0.3, azimuthal (y) 0.4, axial -0.1
  s.add_sphere(place(o, a, Vec3::UnitX(), 0.0, rho), kRadius, v0);
  s.add_cylinder(o, a, kCylinder, true);
  s.set_dt(0.002 * std::sqrt(m / kn));
  s.start();
  const BounceRecord rec = bounce(s, o, a, true);
  REQUIRE(rec.contact_steps > 500);
  CHECK(rec.worst_normal < 1e-12);
  // In free flight (x - o) x v is constant, so these are the values at the wall.
  const double l_before = (rec.x_before - o).cross(rec.v_before).dot(a);
  const double l_after = (rec.x_after - o).cross(rec.v_after).dot(a);
  CHECK(l_after == Approx(l_before).epsilon(1e-6));
  CHECK(rec.v_after.norm() == Approx(v0.norm()).epsilon(1e-3));
  CHECK(rec.v_after.z() == Approx(v0.z()).epsilon(1e-12));
  // Moving inwards again: the distance from the axis decreases.
  CHECK(perpendicular_part(rec.x_after - o, a).dot(perpendicular_part(rec.v_after, a)) < 0.0);
}

TEST_CASE("sphere resting against the inside of a vertical cylinder under sideways gravity",
          "[unit][wall]") {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.3);
  mat.local_damping = 0.7;
  Scenario s(mat);
  const Vec3 o(0.002, 0.001, 0), a = Vec3::UnitZ();
  const Vec3 gravity(-9.81 * std::cos(0.3), -9.81 * std::sin(0.3), 0);  // towards the wall
  const Vec3 e = gravity.normalized();
  s.add_sphere(place(o, a, e, 0.01, kCylinder - kRadius - 1e-5), kRadius);
  s.add_cylinder(o, a, kCylinder, true);
  s.state.gravity = gravity;
  s.set_dt(2e-6);
  s.start();
  s.step(100000);
  const double m = s.state.bodies.mass[0];
  const Vec3 reaction = s.state.walls[0].force;
  const Vec3 on_sphere = s.state.bodies.f[0] - m * gravity;
  INFO("reaction " << reaction.transpose() << ", m g " << (m * gravity).transpose());
  CHECK((reaction - m * gravity).norm() < 1e-9 * m * gravity.norm());
  CHECK((reaction + on_sphere).norm() < 1e-12 * m * gravity.norm());
  const Vec3 n = s.state.wall_contacts.touch[0].normal;  // the only entry
  CHECK((n + e).norm() < 1e-9);  // radial, pointing from the wall to the axis
  CHECK(s.state.bodies.v[0].norm() < 1e-9);
}
