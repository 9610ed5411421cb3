#include <catch2/catch.hpp>
#include <cmath>

#include "core/packing.hpp"

using dem::core::CylinderBound;
using dem::core::LatticeSpec;
using dem::core::RandomPackSpec;
using dem::core::SphereSeed;
using dem::core::Vec3;

namespace {

double axis_distance(const CylinderBound& c, const Vec3& x) {
  const Vec3 d = x - c.point;
  return (d - d.dot(c.axis) * c.axis).norm();
}

}  // namespace

TEST_CASE("random packing inside a cylinder: every sphere wholly inside, none overlapping",
          "[packing]") {
  const CylinderBound cyl{Vec3(0.01, -0.02, 0.0), Vec3(0, 0, 1), 0.05};
  RandomPackSpec spec;
  spec.region = {Vec3(-0.05, -0.08, 0.0), Vec3(0.07, 0.04, 0.3)};  // larger than the cylinder
  spec.inside = cyl;
  spec.radius_min = 0.004, spec.radius_max = 0.006;
  spec.count = 300;
  spec.seed = 5;
  const std::vector<SphereSeed> out = dem::core::random_packing(spec);
  REQUIRE(out.size() == 300);
  double reach = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    CHECK(axis_distance(cyl, out[i].x) <= cyl.radius - out[i].r);
    reach = std::max(reach, axis_distance(cyl, out[i].x) + out[i].r);
    for (std::size_t j = 0; j < i; ++j)
      CHECK((out[i].x - out[j].x).norm() >= out[i].r + out[j].r);
  }
  CHECK(reach > 0.9 * cyl.radius);  // the spheres fill the cylinder out to its wall
}

TEST_CASE("lattice clipped to a cylinder keeps exactly the sites inside", "[packing]") {
  LatticeSpec spec;
  spec.region = {Vec3(-0.1, -0.1, 0.0), Vec3(0.1, 0.1, 0.04)};
  spec.radius = 0.005;
  spec.spacing = 0.011;
  spec.seed = 1;
  const std::vector<SphereSeed> all = dem::core::lattice_packing(spec);
  spec.inside = CylinderBound{Vec3::Zero(), Vec3(0, 0, 1), 0.07};
  const std::vector<SphereSeed> kept = dem::core::lattice_packing(spec);
  std::size_t inside = 0;
  for (const SphereSeed& s : all)
    if (std::hypot(s.x.x(), s.x.y()) <= 0.07 - s.r) ++inside;
  CHECK(kept.size() == inside);
  CHECK(kept.size() < all.size());
  CHECK(kept.size() > 0);
  for (const SphereSeed& s : kept) CHECK(std::hypot(s.x.x(), s.x.y()) <= 0.07 - s.r);
}
