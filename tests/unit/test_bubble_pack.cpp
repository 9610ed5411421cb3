// Bubble Pack (MODELS.md c.4): an icosphere is one pebble, a cube reaches stated fill and
// deviation targets, a larger distance_deg gives more pebbles and a better fit, the pebbles obey
// the acceptance rule, results are bitwise reproducible, bad input is rejected by name; and the
// union-volume estimate against closed forms (MODELS.md c.1 lens formula).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "core/bubble_pack.hpp"
#include "core/errors.hpp"
#include "core/particle_shape.hpp"
#include "core/tri_mesh.hpp"
#include "support/mesh_shapes.hpp"

using dem::core::bubble_pack;
using dem::core::BubblePackParams;
using dem::core::BubblePackResult;
using dem::core::build_tri_mesh;
using dem::core::InputError;
using dem::core::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;

BubblePackParams params(double distance_deg, double ratio = 0.3) {
  BubblePackParams p;
  p.distance_deg = distance_deg;
  p.ratio = ratio;
  return p;
}

const dem::core::TriMesh& unit_cube() {
  static const auto mesh = build_tri_mesh(dem::testing::cube_soup(Vec3::Zero(), 1.0), "cube");
  return mesh;
}

const dem::core::TriMesh& limestone() {
  static const auto mesh = [] {
    dem::core::AngularParticleParams shape;
    shape.seed = 7;
    return build_tri_mesh(dem::core::angular_particle_soup(shape), "limestone");
  }();
  return mesh;
}

// Step 4 holds between every pair of output pebbles: none inside another, and every overlapping
// pair meets at a valley angle psi = 180 - theta <= distance_deg.
void check_acceptance_rule(const BubblePackResult& r, double distance_deg) {
  const double cos_theta_max = -std::cos(distance_deg * kPi / 180.0);
  for (std::size_t s = 1; s < r.radii.size(); ++s)
    for (std::size_t t = 0; t < s; ++t) {
      const double d = (r.centres[s] - r.centres[t]).norm();
      if (d >= r.radii[s] + r.radii[t]) continue;
      REQUIRE(d + r.radii[s] > r.radii[t]);
      const double cos_theta = (r.radii[s] * r.radii[s] + r.radii[t] * r.radii[t] - d * d) /
                               (2.0 * r.radii[s] * r.radii[t]);
      REQUIRE(cos_theta <= cos_theta_max);
    }
}

void check_order(const BubblePackResult& r, double ratio) {
  REQUIRE(!r.radii.empty());
  REQUIRE(r.radii.front() == r.r_max);
  for (std::size_t i = 1; i < r.radii.size(); ++i) REQUIRE(r.radii[i] <= r.radii[i - 1]);
  REQUIRE(r.radii.back() >= ratio * r.r_max);
}

bool same_bits(const BubblePackResult& a, const BubblePackResult& b) {
  if (a.radii.size() != b.radii.size() || a.centres.size() != b.centres.size()) return false;
  const auto bytes = [](double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
  };
  for (std::size_t i = 0; i < a.radii.size(); ++i) {
    if (bytes(a.radii[i]) != bytes(b.radii[i])) return false;
    for (int k = 0; k < 3; ++k)
      if (bytes(a.centres[i][k]) != bytes(b.centres[i][k])) return false;
  }
  return bytes(a.union_volume) == bytes(b.union_volume) &&
         bytes(a.max_surface_deviation) == bytes(b.max_surface_deviation);
}

}  // namespace

// A polyhedral sphere of radius 1: every shrinking ball is about the whole sphere, so the first
// pebble swallows or nearly coincides with (psi ~ 180 deg > 150 deg) every other candidate. The
// pebble radius lies between the smallest face-plane distance (the inradius) and 1.
TEST_CASE("bubble pack of an icosphere is one pebble of the sphere's size", "[unit][bubble]") {
  for (int level : {3, 4}) {
    CAPTURE(level);
    const auto mesh = build_tri_mesh(dem::core::icosphere_soup(level, 1.0), "icosphere");
    double inradius = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      inradius = std::min(inradius, mesh.normals[t].dot(mesh.vertices[mesh.triangles[t][0]]));
    const double facet_error = 1.0 - inradius;  // 0.0075 (level 3), 0.0019 (level 4)
    const BubblePackResult r = bubble_pack(mesh, BubblePackParams{});
    REQUIRE(r.radii.size() == 1);
    CHECK(r.radii[0] >= inradius - 0.1 * facet_error);
    CHECK(r.radii[0] <= 1.0);
    CHECK(r.centres[0].norm() <= facet_error);
    CHECK(std::abs(r.union_volume_ratio - 1.0) < 0.02);
    CHECK(std::abs(r.union_volume_ratio - 1.0) < 1.5 * facet_error);
    CHECK(r.union_volume == Approx(4.0 / 3.0 * kPi * std::pow(r.radii[0], 3)).epsilon(1e-4));
    CHECK(r.max_surface_deviation <= 1.1 * facet_error);  // measured 0.0045 (3), 0.0011 (4)
    CHECK(r.max_surface_deviation_relative ==
          Approx(r.max_surface_deviation / r.equivalent_radius));
    CHECK(r.mesh_volume == dem::core::signed_volume(mesh));
  }
}

// Unit cube, distance 150, ratio 0.3. Measured: 77 pebbles, r_max 0.483, union/mesh 0.881,
// largest deviation 0.168 (at the corners, where the smallest pebbles are refused by the valley
// rule), protrusion 0.0007. A pebble outside the cube, wrong normals or a missing valley rule
// fail these.
TEST_CASE("bubble pack of a cube reaches its fill and deviation targets", "[unit][bubble]") {
  const BubblePackResult r = bubble_pack(unit_cube(), params(150.0));
  check_order(r, 0.3);
  check_acceptance_rule(r, 150.0);
  CHECK(r.r_max > 0.45);
  CHECK(r.r_max <= 0.5);
  CHECK(r.radii.size() >= 40);
  CHECK(r.radii.size() <= 150);
  CHECK(r.union_volume_ratio >= 0.85);
  CHECK(r.union_volume_ratio <= 1.0);
  CHECK(r.max_surface_deviation <= 0.19);
  CHECK(r.max_protrusion <= 0.005);
  for (std::size_t i = 0; i < r.radii.size(); ++i)
    for (int k = 0; k < 3; ++k) {  // inside the cube, up to the sampling error
      CHECK(r.centres[i][k] - r.radii[i] >= -0.005);
      CHECK(r.centres[i][k] + r.radii[i] <= 1.005);
    }
  // The same at another scale and place: the algorithm has no absolute length in it (only
  // rounding at the cube's many tied candidates differs: 78 pebbles instead of 77).
  const auto big = build_tri_mesh(dem::testing::cube_soup(Vec3(-3, 5, 2), 10.0), "big cube");
  const BubblePackResult s = bubble_pack(big, params(150.0));
  CHECK(s.sample_spacing == Approx(10.0 * r.sample_spacing).epsilon(1e-12));
  CHECK(s.r_max == Approx(10.0 * r.r_max).epsilon(1e-12));
  CHECK(std::abs(static_cast<double>(s.radii.size()) - static_cast<double>(r.radii.size())) <=
        0.05 * static_cast<double>(r.radii.size()));
  CHECK(s.union_volume_ratio == Approx(r.union_volume_ratio).epsilon(0.01));
  CHECK(s.max_surface_deviation == Approx(10.0 * r.max_surface_deviation).epsilon(0.02));
}

// Measured (pebbles, union/mesh, deviation): cube 120: 22, 0.775, 0.224; 160: 150, 0.908, 0.155.
// Limestone example (seed 7) 120: 25, 0.839, 0.094; 160: 161, 0.968, 0.037 (r_eq 0.5).
TEST_CASE("bubble pack: a larger distance_deg gives more pebbles and a closer fit",
          "[unit][bubble]") {
  for (const auto* mesh : {&unit_cube(), &limestone()}) {
    CAPTURE(mesh->source_name);
    const BubblePackResult coarse = bubble_pack(*mesh, params(120.0));
    const BubblePackResult fine = bubble_pack(*mesh, params(160.0));
    check_acceptance_rule(coarse, 120.0);
    check_acceptance_rule(fine, 160.0);
    check_order(fine, 0.3);
    CHECK(fine.radii.size() >= 3 * coarse.radii.size());
    CHECK(fine.union_volume_ratio > coarse.union_volume_ratio + 0.05);
    CHECK(fine.max_surface_deviation < 0.8 * coarse.max_surface_deviation);
    CHECK(fine.r_max == coarse.r_max);  // same samples, same shrinking balls
  }
  const BubblePackResult l150 = bubble_pack(limestone(), params(150.0));
  CHECK(l150.union_volume_ratio >= 0.92);              // measured 0.944 (79 pebbles)
  CHECK(l150.max_surface_deviation_relative <= 0.12);  // measured 0.093
}

TEST_CASE("bubble pack is bitwise reproducible and honours max_pebbles", "[unit][bubble]") {
  const BubblePackResult a = bubble_pack(limestone(), params(150.0));
  const BubblePackResult b = bubble_pack(limestone(), params(150.0));
  CHECK(same_bits(a, b));
  BubblePackParams capped = params(150.0);
  capped.max_pebbles = 5;
  const BubblePackResult c = bubble_pack(limestone(), capped);
  REQUIRE(c.radii.size() == 5);
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(c.radii[i] == a.radii[i]);
    CHECK(c.centres[i] == a.centres[i]);
  }
  CHECK(c.union_volume_ratio < a.union_volume_ratio);
}

// A finer explicit spacing changes the answer only at the sampling error.
TEST_CASE("bubble pack with an explicit finer sample spacing agrees", "[unit][bubble]") {
  const BubblePackResult automatic = bubble_pack(unit_cube(), params(150.0));
  BubblePackParams p = params(150.0);
  p.sample_spacing = 0.5 * automatic.sample_spacing;
  const BubblePackResult fine = bubble_pack(unit_cube(), p);
  CHECK(fine.sample_spacing == p.sample_spacing);
  CHECK(fine.samples > 3 * automatic.samples);
  CHECK(fine.r_max == Approx(automatic.r_max).epsilon(0.05));
  CHECK(fine.union_volume_ratio == Approx(automatic.union_volume_ratio).epsilon(0.03));
  CHECK(fine.max_surface_deviation == Approx(automatic.max_surface_deviation).epsilon(0.15));
}

TEST_CASE("bubble pack rejects bad parameters and bad meshes by name", "[unit][bubble]") {
  using Catch::Matchers::Contains;
  const auto& cube = unit_cube();
  auto with = [](auto edit) {
    BubblePackParams p;
    edit(p);
    return p;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double ratio : {0.0, 1.0, -0.1, 1.5, nan})
    CHECK_THROWS_WITH(bubble_pack(cube, with([&](auto& p) { p.ratio = ratio; })),
                      Contains("ratio") && Contains("'cube'"));
  for (double distance : {0.0, 180.0, -10.0, 200.0, nan})
    CHECK_THROWS_WITH(bubble_pack(cube, with([&](auto& p) { p.distance_deg = distance; })),
                      Contains("distance_deg"));
  CHECK_THROWS_WITH(bubble_pack(cube, with([](auto& p) { p.max_pebbles = -1; })),
                    Contains("max_pebbles"));
  CHECK_THROWS_WITH(bubble_pack(cube, with([](auto& p) { p.sample_spacing = -1.0; })),
                    Contains("sample_spacing"));
  CHECK_THROWS_WITH(bubble_pack(cube, with([](auto& p) { p.sample_spacing = 1e-5; })),
                    Contains("sample_spacing") && Contains("surface samples"));
  CHECK_THROWS_WITH(bubble_pack(cube, with([](auto& p) { p.volume_columns = 8; })),
                    Contains("volume_columns"));

  auto open = dem::testing::cube_soup(Vec3::Zero(), 1.0);
  open.pop_back();
  CHECK_THROWS_WITH(bubble_pack(build_tri_mesh(open, "open_cube.stl"), BubblePackParams{}),
                    Contains("open_cube.stl") && Contains("not closed"));
  auto inward = dem::testing::cube_soup(Vec3::Zero(), 1.0);
  for (auto& tri : inward) std::swap(tri[1], tri[2]);
  CHECK_THROWS_WITH(bubble_pack(build_tri_mesh(inward, "inward_cube.stl"), BubblePackParams{}),
                    Contains("inward_cube.stl") && Contains("inwards"));
  CHECK_THROWS_AS(bubble_pack(build_tri_mesh(open, "x"), BubblePackParams{}), InputError);
}

// Union volume: one sphere, two overlapping spheres (V1 + V2 - V_lens, MODELS.md c.1), two apart,
// one inside another.
TEST_CASE("union-of-spheres volume estimate against closed forms", "[unit][bubble]") {
  using dem::core::estimate_union_volume;
  const double v1 = 4.0 / 3.0 * kPi;
  CHECK(estimate_union_volume({Vec3(0.1, 0.2, 0.3)}, {1.0}, 256) == Approx(v1).epsilon(1e-5));
  CHECK(estimate_union_volume({Vec3(0.1, 0.2, 0.3)}, {1.0}, 64) == Approx(v1).epsilon(1e-3));
  const double r1 = 1.0, r2 = 0.6, d = 1.1;
  const double lens = kPi * std::pow(r1 + r2 - d, 2) *
                      (d * d + 2.0 * d * (r1 + r2) - 3.0 * std::pow(r1 - r2, 2)) / (12.0 * d);
  const double v2 = 4.0 / 3.0 * kPi * std::pow(r2, 3);
  const Vec3 axis = Vec3(1.0, 2.0, -0.5).normalized();
  CHECK(estimate_union_volume({Vec3::Zero(), d * axis}, {r1, r2}, 512) ==
        Approx(v1 + v2 - lens).epsilon(1e-4));
  CHECK(estimate_union_volume({Vec3::Zero(), Vec3(3.0, 0.0, 1.0)}, {r1, r2}, 512) ==
        Approx(v1 + v2).epsilon(1e-4));
  CHECK(estimate_union_volume({Vec3::Zero(), Vec3(0.2, 0.1, 0.0)}, {r1, r2}, 256) ==
        Approx(v1).epsilon(1e-4));
  CHECK(estimate_union_volume({}, {}, 64) == 0.0);
}
