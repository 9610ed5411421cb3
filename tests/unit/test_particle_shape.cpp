// Angular particle generator (core/particle_shape.hpp) and the ASCII STL writer: closed outward
// meshes for many seeds, the requested elongation and flatness, flat cut facets, reproducible
// bits, parameter checks, and an exact write_stl -> read_stl round trip.
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "core/errors.hpp"
#include "core/particle_shape.hpp"
#include "core/tri_mesh.hpp"
#include "io/mesh_reader.hpp"
#include "io/stl_writer.hpp"
#include "support/test_helpers.hpp"

using dem::core::angular_particle_soup;
using dem::core::AngularParticleParams;
using dem::core::build_tri_mesh;
using dem::core::InputError;
using dem::core::Mat3;
using dem::core::Vec3;
using Soup = std::vector<std::array<Vec3, 3>>;
namespace fs = std::filesystem;

namespace {

using dem::testing::scratch_dir;

constexpr double kPi = std::numbers::pi;

AngularParticleParams shape(std::uint64_t seed, double elongation = 1.4, double flatness = 1.3) {
  AngularParticleParams p;
  p.seed = seed;
  p.elongation = elongation;
  p.flatness = flatness;
  return p;
}

// Extents along the principal axes of the solid (its own computation: second moment of the
// signed tetrahedra about the centroid), sorted descending.
Vec3 principal_extents(const Soup& soup, Vec3* centroid_out = nullptr) {
  double volume = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 c = Mat3::Zero();
  for (const auto& [a, b, d] : soup) {
    const double vt = a.dot(b.cross(d)) / 6.0;
    const Vec3 s = a + b + d;
    volume += vt;
    first += vt * s / 4.0;
    c += (vt / 20.0) *
         (a * a.transpose() + b * b.transpose() + d * d.transpose() + s * s.transpose());
  }
  const Vec3 centroid = first / volume;
  if (centroid_out) *centroid_out = centroid;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(c - volume * centroid * centroid.transpose());
  Vec3 extent;
  for (int k = 0; k < 3; ++k) {
    const Vec3 axis = eig.eigenvectors().col(k);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& tri : soup)
      for (const Vec3& v : tri) {
        lo = std::min(lo, v.dot(axis));
        hi = std::max(hi, v.dot(axis));
      }
    extent[k] = hi - lo;
  }
  std::sort(extent.data(), extent.data() + 3, std::greater<>());
  return extent;
}

bool same_bits(const Soup& a, const Soup& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(std::array<Vec3, 3>)) == 0;
}

// Triangles sharing an edge with a neighbour of the same normal (within 1e-9): flat facets.
int coplanar_triangles(const dem::core::TriMesh& mesh) {
  int count = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int e : mesh.triangle_edges[t]) {
      bool flat = false;
      for (int u : dem::core::edge_triangles(mesh, e))
        if (u != static_cast<int>(t) && (mesh.normals[u] - mesh.normals[t]).norm() < 1e-9)
          flat = true;
      if (flat) {
        ++count;
        break;
      }
    }
  return count;
}

// Largest height of a vertex above the plane of a triangle: <= 0 for a convex surface.
double largest_height_above_a_face(const dem::core::TriMesh& mesh) {
  double largest = -std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3& a = mesh.vertices[mesh.triangles[t][0]];
    for (const Vec3& v : mesh.vertices) largest = std::max(largest, mesh.normals[t].dot(v - a));
  }
  return largest;
}

}  // namespace

TEST_CASE("angular particles are closed, outward, convex, of unit equivalent diameter",
          "[unit][shape]") {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    CAPTURE(seed);
    const Soup soup = angular_particle_soup(shape(seed));
    REQUIRE(soup.size() == 20u * 64u);
    const auto mesh = build_tri_mesh(soup, "particle");  // throws on a degenerate triangle
    REQUIRE(mesh.vertices.size() == 642u);               // nothing welded away
    REQUIRE(dem::core::is_closed(mesh));
    CHECK(dem::core::signed_volume(mesh) == Approx(kPi / 6.0).epsilon(1e-12));
    Vec3 centroid;
    principal_extents(soup, &centroid);
    CHECK(centroid.norm() < 1e-12);
    CHECK(coplanar_triangles(mesh) > 100);            // the cut facets (measured 420-810 of 1280)
    CHECK(largest_height_above_a_face(mesh) < 1e-9);  // convex (before 3b: dents up to 0.04)
  }
}

TEST_CASE("angular particles have the requested elongation and flatness", "[unit][shape]") {
  for (const auto& [e, f] : {std::pair{1.4, 1.3}, std::pair{2.0, 1.5}, std::pair{1.2, 2.5}})
    for (std::uint64_t seed : {3u, 11u, 29u}) {
      CAPTURE(e, f, seed);
      const Vec3 extent = principal_extents(angular_particle_soup(shape(seed, e, f)));
      CHECK(extent[0] / extent[1] == Approx(e).epsilon(1e-6));
      CHECK(extent[1] / extent[2] == Approx(f).epsilon(1e-6));
    }
}

// Step 4 stretches the icosphere to equal extents along its principal axes: by 2e-4 at level 2.
TEST_CASE("angular particles: no facets and no elongation is a sphere", "[unit][shape]") {
  AngularParticleParams p = shape(5, 1.0, 1.0);
  p.facets = 0;
  p.subdivisions = 2;
  const Soup soup = angular_particle_soup(p);
  REQUIRE(soup.size() == 320u);
  const double radius = soup[0][0].norm();
  for (const auto& tri : soup)
    for (const Vec3& v : tri) CHECK(v.norm() == Approx(radius).epsilon(1e-3));
  CHECK(coplanar_triangles(build_tri_mesh(soup, "sphere")) == 0);
  const auto ico = dem::core::icosphere_soup(2, 2.5);
  REQUIRE(ico.size() == 320u);
  const auto mesh = build_tri_mesh(ico, "icosphere");
  CHECK(dem::core::is_closed(mesh));
  CHECK(dem::core::signed_volume(mesh) == Approx(4.0 / 3.0 * kPi * std::pow(2.5, 3)).epsilon(0.04));
}

TEST_CASE("angular particles: same seed same bits, other seeds other shapes", "[unit][shape]") {
  const Soup a = angular_particle_soup(shape(7));
  CHECK(same_bits(a, angular_particle_soup(shape(7))));
  for (std::uint64_t seed : {1u, 8u, 1000u}) {
    const Soup b = angular_particle_soup(shape(seed));
    double largest = 0.0;
    for (std::size_t t = 0; t < a.size(); ++t)
      for (int c = 0; c < 3; ++c) largest = std::max(largest, (a[t][c] - b[t][c]).norm());
    CHECK(largest > 0.01);
  }
}

TEST_CASE("angular particle parameters out of range are rejected by name", "[unit][shape]") {
  using Catch::Matchers::Contains;
  auto with = [](auto edit) {
    AngularParticleParams p;
    edit(p);
    return p;
  };
  CHECK_THROWS_WITH(angular_particle_soup(with([](auto& p) { p.elongation = 0.9; })),
                    Contains("elongation"));
  CHECK_THROWS_WITH(angular_particle_soup(with([](auto& p) { p.flatness = std::nan(""); })),
                    Contains("flatness"));
  CHECK_THROWS_WITH(angular_particle_soup(with([](auto& p) { p.facets = -1; })),
                    Contains("facets"));
  CHECK_THROWS_WITH(angular_particle_soup(with([](auto& p) { p.cut_depth = 1.0; })),
                    Contains("cut_depth"));
  CHECK_THROWS_WITH(angular_particle_soup(with([](auto& p) { p.subdivisions = 8; })),
                    Contains("subdivisions"));
  CHECK_THROWS_AS(dem::core::icosphere_soup(2, -1.0), InputError);
}

TEST_CASE("write_stl then read_stl gives the same triangles", "[unit][shape]") {
  const Soup soup = angular_particle_soup(shape(7));
  const std::string path = (scratch_dir() / "particle.stl").string();
  dem::io::write_stl(path, soup, "limestone example");
  CHECK_FALSE(fs::exists(path + ".partial"));
  {
    std::ifstream in(path);
    std::string first_line;
    std::getline(in, first_line);
    CHECK(first_line == "solid limestone_example");
  }
  CHECK(same_bits(dem::io::read_stl(path), soup));  // shortest exact decimal form

  dem::io::write_stl(path, soup, "limestone", 9);  // overwrites
  const Soup nine = dem::io::read_stl(path);
  REQUIRE(nine.size() == soup.size());
  double largest = 0.0;
  for (std::size_t t = 0; t < soup.size(); ++t)
    for (int c = 0; c < 3; ++c) largest = std::max(largest, (nine[t][c] - soup[t][c]).norm());
  CHECK(largest < 1e-8);  // 9 significant digits of numbers below 1
  CHECK(dem::core::is_closed(build_tri_mesh(nine, path)));
}

TEST_CASE("write_stl errors leave no file behind", "[unit][shape]") {
  using Catch::Matchers::Contains;
  const Soup soup = angular_particle_soup(shape(2));
  const std::string missing = (scratch_dir() / "no_such_dir" / "x.stl").string();
  CHECK_THROWS_WITH(dem::io::write_stl(missing, soup, "x"), Contains(missing));
  CHECK_FALSE(fs::exists(missing));
  CHECK_FALSE(fs::exists(missing + ".partial"));
  const std::string path = (scratch_dir() / "bad.stl").string();
  CHECK_THROWS_AS(dem::io::write_stl(path, {}, "x"), InputError);
  CHECK_THROWS_AS(dem::io::write_stl(path, soup, "x", 18), InputError);
  Soup bad = soup;
  bad[3][1].y() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(dem::io::write_stl(path, bad, "x"), Contains("triangle 4"));
  CHECK_FALSE(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".partial"));
}
