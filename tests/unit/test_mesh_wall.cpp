// Triangle-mesh walls through the production wall machinery (core::Wall of kind kMesh, wall
// contact list, wall kernel, exact wall reactions): a sphere rolling across the seam of a flat
// two-triangle plate, a plate against the equivalent plane, and spheres pushed off a convex edge
// and a vertex of a cube (MODELS.md section 0: the normal points from the closest wall point to
// the centre).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <vector>

#include "core/linear_contact.hpp"
#include "support/mesh_shapes.hpp"
#include "support/scenario.hpp"

using dem::core::Vec3;
using dem::testing::Scenario;

namespace {

using dem::testing::Soup;
using dem::testing::add_quad;
using dem::testing::cube_soup;


// The square [-half, half]^2 in the plane z = 0; its seam is the diagonal y = x.
Soup square_plate(double half) {
  Soup soup;
  add_quad(soup, Vec3(-half, -half, 0), Vec3(2 * half, 0, 0), Vec3(0, 2 * half, 0));
  return soup;
}

double sphere_mass(double r, double density = 2650.0) {
  return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

int touch_count(const dem::core::State& s) {
  int n = 0;
  for (std::size_t e = 0; e < s.wall_contacts.size(); ++e) n += s.wall_contacts.n_touch[e];
  return n;
}

// The first touch of the single sphere (its normal), or zero if there is none.
Vec3 first_touch_normal(const dem::core::State& s) {
  for (std::size_t e = 0; e < s.wall_contacts.size(); ++e)
    if (s.wall_contacts.n_touch[e] > 0)
      return s.wall_contacts.touch[e * dem::core::kMaxWallTouches].normal;
  return Vec3::Zero();
}

}  // namespace

// Rolling down a slope of angle theta (gravity tilted, plate flat): rolling without slip needs
// the static friction force (2/7) m g sin(theta) up the slope, and the normal force is
// m g cos(theta). The sphere rolls along x at y = 0 and crosses the seam y = x at x = 0. A bump
// would show in the normal force, a lost shear history as a drop of the friction force.
TEST_CASE("sphere rolling across the seam of a two-triangle mesh plate feels no bump",
          "[unit][mesh][wall]") {
  auto mat = dem::testing::test_material(318e6, 1.5, 0.5);
  mat.damp_normal = 0.3;  // settle the start-up oscillations of both springs
  mat.damp_shear = 0.3;
  Scenario s(mat);
  const double r = 0.0085, g = 9.81, theta = 10.0 * std::numbers::pi / 180.0;
  const double m = sphere_mass(r);
  const double kn = dem::core::linear_kn_wall(318e6, r);
  const double normal = m * g * std::cos(theta), friction = 2.0 / 7.0 * m * g * std::sin(theta);
  const double v0 = 0.5, x0 = -0.02;
  s.add_sphere(Vec3(x0, 0, r - normal / kn), r, Vec3(v0, 0, 0));
  s.state.bodies.w[0] = Vec3(0, v0 / r, 0);  // rolling from the start
  s.add_mesh_wall(square_plate(0.05), "plate");
  s.state.gravity = Vec3(g * std::sin(theta), 0, -g * std::cos(theta));
  s.set_dt(2e-6);
  s.start();
  s.step(5000);  // 10 ms: the transients die out, the sphere is still ~15 mm before the seam
  REQUIRE(s.state.bodies.x[0].x() < -1.5 * r);

  double dev_near = 0.0, dev_far = 0.0;  // max |Fn - m g cos| / (m g cos) near / away from seam
  double fs_min_near = 1e300, fs_max_jump = 0.0, fs_dev = 0.0;
  int wrong_touch_count = 0, near_steps = 0;
  double fx_prev = s.state.walls[0].force.x();
  while (s.state.bodies.x[0].x() < 1.5 * r) {
    s.step();
    const Vec3 f = s.state.walls[0].force;  // reaction on the wall
    const Vec3 c = s.state.bodies.x[0];
    if (touch_count(s.state) != 1) ++wrong_touch_count;
    const double dev = std::fabs(-f.z() - normal) / normal;
    const bool near = std::fabs(c.x() - c.y()) / std::sqrt(2.0) < 0.5 * r;  // contact near seam
    (near ? dev_near : dev_far) = std::max(near ? dev_near : dev_far, dev);
    if (near) {
      ++near_steps;
      fs_min_near = std::min(fs_min_near, f.x());
    }
    fs_dev = std::max(fs_dev, std::fabs(f.x() - friction) / friction);
    fs_max_jump = std::max(fs_max_jump, std::fabs(f.x() - fx_prev) / friction);
    fx_prev = f.x();
  }
  INFO("normal deviation near the seam " << dev_near << ", away " << dev_far);
  INFO("friction: min near the seam " << fs_min_near / friction << " of the expected, max jump "
                                      << fs_max_jump << ", max deviation " << fs_dev);
  REQUIRE(near_steps > 100);
  CHECK(wrong_touch_count == 0);
  CHECK(dev_far < 1e-6);
  CHECK(dev_near < 1e-6);
  CHECK(dev_near <= 10.0 * dev_far + 1e-12);
  CHECK(fs_min_near > 0.99 * friction);
  CHECK(fs_max_jump < 1e-3);
  CHECK(fs_dev < 1e-2);
}

TEST_CASE("a two-triangle mesh plate gives the contact force of the equivalent plane",
          "[unit][mesh][wall]") {
  const double r = 0.0085;
  auto mat = dem::testing::test_material(318e6, 1.5, 0.32);
  SECTION("at rest under gravity") {
    mat.local_damping = 0.7;
    Scenario plane(mat), mesh(mat);
    for (Scenario* s : {&plane, &mesh}) {
      s->add_sphere(Vec3(0.003, -0.002, r + 1e-4), r);
      s->state.gravity = Vec3(0, 0, -9.81);
      s->set_dt(5e-6);
    }
    plane.add_plane(Vec3::Zero(), Vec3::UnitZ());
    mesh.add_mesh_wall(square_plate(0.05));
    plane.start();
    mesh.start();
    plane.step(100000);
    mesh.step(100000);
    const double mg = sphere_mass(r) * 9.81;
    CHECK(mesh.state.walls[0].force.z() == Approx(-mg).epsilon(1e-9));
    CHECK((mesh.state.walls[0].force - plane.state.walls[0].force).norm() < 1e-9 * mg);
  }
  SECTION("step by step through an oblique bounce with friction") {
    Scenario plane(mat), mesh(mat);
    for (Scenario* s : {&plane, &mesh}) {
      s->add_sphere(Vec3(0.003, -0.002, r + 1e-5), r, Vec3(0.3, 0.1, -0.2));
      s->state.bodies.w[0] = Vec3(5, -20, 3);
      s->set_dt(1e-7);
    }
    plane.add_plane(Vec3::Zero(), Vec3::UnitZ());
    mesh.add_mesh_wall(square_plate(0.05));
    plane.start();
    mesh.start();
    double peak = 0.0, worst = 0.0;
    int contact_steps = 0;
    for (int k = 0; k < 3000; ++k) {
      plane.step();
      mesh.step();
      const Vec3 fp = plane.state.walls[0].force, fm = mesh.state.walls[0].force;
      if (fp.norm() > 0.0) ++contact_steps;
      peak = std::max(peak, fp.norm());
      worst = std::max(worst, (fp - fm).norm());
    }
    INFO("contact steps " << contact_steps << ", peak force " << peak << ", worst difference "
                          << worst);
    REQUIRE(contact_steps > 100);
    CHECK(worst < 1e-9 * peak);
    CHECK((plane.state.bodies.v[0] - mesh.state.bodies.v[0]).norm() < 1e-9);
    CHECK((plane.state.bodies.w[0] - mesh.state.bodies.w[0]).norm() < 1e-9 / r);
  }
}

// A sphere overlapping a convex feature by delta0, at rest, centre on the line p + s u from the
// edge (vertex) point p: the force is kn delta0 u along the feature's normal u (not a face
// normal), and the sphere is pushed off along u with speed delta0 sqrt(kn / m) (energy), no spin.
TEST_CASE(
    "a sphere pushed off a convex edge or vertex of a cube mesh moves along the feature "
    "normal",
    "[unit][mesh][wall]") {
  const double side = 0.1, r = 0.01, delta0 = 1e-5;
  const double phi = 30.0 * std::numbers::pi / 180.0;
  struct Case {
    const char* name;
    Vec3 point, normal;
  };
  const Case cases[] = {
      {"edge y = 0, z = side", Vec3(0.5 * side, 0, side), Vec3(0, -std::sin(phi), std::cos(phi))},
      {"vertex (side, side, side)", Vec3::Constant(side), Vec3(1, 2, 3).normalized()},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    Scenario s(dem::testing::test_material(1e8, 1.5, 0.3));
    const double m = sphere_mass(r);
    const double kn = dem::core::linear_kn_wall(1e8, r);
    s.add_sphere(c.point + (r - delta0) * c.normal, r);
    s.add_mesh_wall(cube_soup(Vec3::Zero(), side), "cube");
    s.set_dt(0.01 * std::sqrt(m / kn));
    s.start();
    s.step();
    REQUIRE(touch_count(s.state) == 1);
    const Vec3 n = first_touch_normal(s.state);
    CHECK((n - c.normal).norm() < 1e-12);
    const Vec3 reaction = s.state.walls[0].force;
    CHECK((reaction + kn * delta0 * c.normal).norm() < 1e-9 * kn * delta0);
    for (int k = 0; k < 10000 && touch_count(s.state) > 0; ++k) s.step();
    REQUIRE(touch_count(s.state) == 0);
    const Vec3 v = s.state.bodies.v[0];
    CHECK(v.norm() == Approx(delta0 * std::sqrt(kn / m)).epsilon(1e-3));
    CHECK((v.normalized() - c.normal).norm() < 1e-9);
    CHECK(s.state.bodies.w[0].norm() < 1e-9 * v.norm() / r);
  }
}

// A one-sided mesh (core::Wall::one_sided): a dumbbell clump standing on a plate (normal +z)
// with the centre of its lower pebble a little behind the plate (as after a sphere was replaced
// by a clump at a wall) is pushed back to the front with kn (depth + r); a two-sided plate pulls
// that pebble on through. In front both agree; a pebble centre deeper than r behind is not
// touched. (A sphere whose centre is behind a wall has tunnelled: a fault, test_wall_contact.)
TEST_CASE("a one-sided mesh plate pushes a clump pebble whose centre is behind it to the front",
          "[unit][mesh][wall]") {
  const double r = 0.005, a = 0.01;
  auto force_z = [&](bool one_sided, double lower_pebble_z) {
    Scenario s(dem::testing::test_material(318e6, 1.5, 0.0));
    dem::core::ClumpTemplate t;
    t.name = "dumbbell";
    t.pebble_pos = {Vec3(0, 0, -a), Vec3(0, 0, a)};
    t.pebble_radius = {r, r};
    t.volume = 2.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    t.inertia = Vec3(1e-6, 1e-6, 1e-7);
    t.bounding_radius = a + r;
    s.add_clump(s.add_template(t), Vec3(0.001, 0.002, lower_pebble_z + a), 1.0);
    s.add_mesh_wall(square_plate(0.05), "plate");
    s.state.walls[0].one_sided = one_sided;
    s.state.gravity = Vec3::Zero();
    s.set_dt(1e-7);
    s.start();
    s.step(1);
    return s.state.bodies.f[0].z();
  };
  const double kn = dem::core::linear_kn_wall(318e6, r), depth = 0.002;
  CHECK(force_z(true, -depth) == Approx(kn * (depth + r)).epsilon(1e-3));
  CHECK(force_z(false, -depth) == Approx(-kn * (r - depth)).epsilon(1e-3));  // on through
  CHECK(force_z(true, 0.8 * r) == force_z(false, 0.8 * r));                  // in front: the same
  CHECK(force_z(true, 0.8 * r) == Approx(kn * 0.2 * r).epsilon(1e-3));
  CHECK(force_z(true, -1.5 * r) == 0.0);  // deeper than r behind: out of reach
  // A sphere whose centre is behind the plate has tunnelled: the run stops with a fault.
  Scenario s(dem::testing::test_material(318e6, 1.5, 0.0));
  s.add_sphere(Vec3(0.001, 0.002, -depth), r);
  s.add_mesh_wall(square_plate(0.05), "plate");
  s.state.walls[0].one_sided = true;
  s.set_dt(1e-7);
  s.start();
  CHECK_THROWS_WITH(s.step(1), Catch::Contains("body 1 passed through wall 'plate'"));
}

// [stages.walls] place_above: the highest pebble top under the plan box of a footing plate
// (origin moved), counting pebbles that reach into the box from outside and none beyond it.
TEST_CASE("highest pebble top under a mesh wall's plan", "[unit][mesh][wall]") {
  dem::core::Wall plate;
  plate.kind = dem::core::WallKind::kMesh;
  plate.mesh = std::make_shared<const dem::core::TriMesh>(
      dem::core::build_tri_mesh(square_plate(0.05), "plate"));
  plate.origin = Vec3(1.0, 0.0, 0.3);  // plan box x in [0.95, 1.05], y in [-0.05, 0.05]
  const std::vector<Vec3> x{{1.0, 0.0, 0.10},     // under the middle
                            {0.94, 0.0, 0.12},    // centre outside, its disc reaches in
                            {1.20, 0.0, 0.50},    // beside the plate: ignored
                            {1.0, 0.07, 0.40}};   // beside in y, its disc not reaching in
  const std::vector<double> r{0.01, 0.011, 0.01, 0.015};
  CHECK(dem::core::highest_pebble_top_under(plate, x, r) == Approx(0.131));
  CHECK(dem::core::highest_pebble_top_under(plate, std::span(x).subspan(2), std::span(r).subspan(2)) ==
        -std::numeric_limits<double>::infinity());
}
