// Clump template helpers (core/clump_template): mass scaling and the rigid fit of a template to
// pebble centres read from a file (clumps imported from a LAMMPS Molecules section).
#include <catch2/catch.hpp>

#include "core/clump_template.hpp"
#include "core/clump_replacement.hpp"

namespace {

using dem::core::ClumpTemplate;
using dem::core::Quat;
using dem::core::Vec3;

ClumpTemplate tetra5() {  // the W2 clump: a centre pebble and four on tetrahedral directions
  ClumpTemplate t;
  t.name = "tetra5";
  const double a = 0.3;
  t.pebble_pos = {Vec3::Zero(), Vec3(a, a, a), Vec3(a, -a, -a), Vec3(-a, a, -a), Vec3(-a, -a, a)};
  t.pebble_radius.assign(5, 0.5);
  t.volume = 1.0;
  t.inertia = Vec3(0.2, 0.3, 0.4);
  t.bounding_radius = a * std::sqrt(3.0) + 0.5;
  return t;
}

std::vector<Vec3> placed(const ClumpTemplate& t, const Vec3& x, const Quat& q, double s) {
  std::vector<Vec3> p;
  for (const Vec3& r : t.pebble_pos) p.push_back(x + q * (s * r));
  return p;
}

}  // namespace

TEST_CASE("body mass scales as rho s^3 V and inertia as rho s^5 I", "[clump][template]") {
  const dem::core::BodyMass m = dem::core::body_mass(tetra5(), 2000.0, 0.5);
  CHECK(m.mass == Approx(2000.0 * 0.125));
  CHECK(m.inertia.y() == Approx(2000.0 * 0.03125 * 0.3));
}

TEST_CASE("the rigid fit recovers a template's pose from its pebble centres", "[clump][template]") {
  const ClumpTemplate t = tetra5();
  for (int k = 1; k <= 20; ++k) {
    const Quat q = dem::core::random_orientation(5, k);
    const Vec3 x(0.1 * k, -0.2, 3.0);
    const dem::core::RigidFit fit = dem::core::fit_rigid(t, 2.0, placed(t, x, q, 2.0));
    CHECK(fit.residual < 1e-13);
    CHECK((fit.x - x).norm() < 1e-13);
    CHECK(std::fabs(std::fabs(fit.q.dot(q)) - 1.0) < 1e-13);  // q and -q are the same rotation
  }
}

TEST_CASE("the rigid fit reports a misfit: a moved pebble, a mirror image, a wrong order",
          "[clump][template]") {
  const ClumpTemplate t = tetra5();
  const Quat q = dem::core::random_orientation(5, 3);
  std::vector<Vec3> p = placed(t, Vec3::Zero(), q, 1.0);
  std::vector<Vec3> moved = p;
  moved[2] += Vec3(0.0, 0.01, 0.0);
  CHECK(dem::core::fit_rigid(t, 1.0, moved).residual > 1e-3);
  std::vector<Vec3> mirrored = p;
  for (Vec3& v : mirrored) v.x() = -v.x();  // no proper rotation maps the template onto it
  CHECK(dem::core::fit_rigid(t, 1.0, mirrored).residual > 0.05);
  std::swap(p[1], p[2]);
  CHECK(dem::core::fit_rigid(t, 1.0, p).residual > 0.05);
}
