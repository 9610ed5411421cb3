// Mass properties of clump templates (MODELS.md c.1): the pebble union against closed forms (one
// sphere, two overlapping spheres by the radical-plane split, a dumbbell) and against an
// independent column-grid integrator; the polyhedron formulas on a cube, a rotated box and the
// corner tetrahedron; bad meshes; the principal frame.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "core/errors.hpp"
#include "core/mass_properties.hpp"
#include "core/tri_mesh.hpp"
#include "support/mesh_shapes.hpp"
#include "support/test_helpers.hpp"

using namespace dem::core;

namespace {

using dem::testing::input_error_message;

using dem::testing::add_quad;
using dem::testing::cube_soup;
using dem::testing::Soup;
constexpr double kPi = std::numbers::pi;

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

double ball_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Moments of a ball (centre s = c on an axis, radius r) cut to s in [s0, s1]: V, int s, int s^2,
// int rho^2 (rho = distance from the axis), from the disk slices pi (r^2 - u^2), u = s - c.
struct AxialMoments {
  double v = 0, s1 = 0, s2 = 0, rho2 = 0;
};

AxialMoments ball_slab(double c, double r, double s0, double s1) {
  const double r2 = r * r;
  auto f0 = [&](double u) { return kPi * (r2 * u - u * u * u / 3.0); };
  auto f1 = [&](double u) { return kPi * (r2 * u * u / 2.0 - std::pow(u, 4) / 4.0); };
  auto f2 = [&](double u) { return kPi * (r2 * u * u * u / 3.0 - std::pow(u, 5) / 5.0); };
  auto fp = [&](double u) {
    return 0.5 * kPi * (r2 * r2 * u - 2.0 * r2 * u * u * u / 3.0 + std::pow(u, 5) / 5.0);
  };
  const double u0 = s0 - c, u1 = s1 - c;
  const double d0 = f0(u1) - f0(u0), d1 = f1(u1) - f1(u0), d2 = f2(u1) - f2(u0);
  return {d0, c * d0 + d1, c * c * d0 + 2.0 * c * d1 + d2, fp(u1) - fp(u0)};
}

struct Expected {
  double volume;
  Vec3 centroid;
  Mat3 inertia;
};

// Union of two intersecting spheres at p0 and p0 + d n: by the radical plane s = h (MODELS.md c.1
// lens), it is ball 1 for s <= h plus ball 2 for s >= h, two disjoint slabs.
Expected two_sphere_union(const Vec3& p0, const Vec3& n, double d, double r1, double r2) {
  const double h = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
  const AxialMoments a = ball_slab(0.0, r1, -r1, h), b = ball_slab(d, r2, h, d + r2);
  const double v = a.v + b.v, s_mean = (a.s1 + b.s1) / v;
  const double i_axis = a.rho2 + b.rho2;
  const double i_perp = (a.s2 + b.s2 - v * s_mean * s_mean) + 0.5 * i_axis;
  return {v, p0 + s_mean * n, i_perp * Mat3::Identity() + (i_axis - i_perp) * n * n.transpose()};
}

double lens_volume(double r1, double r2, double d) {
  return kPi * std::pow(r1 + r2 - d, 2) *
         (d * d + 2.0 * d * (r1 + r2) - 3.0 * std::pow(r1 - r2, 2)) / (12.0 * d);
}

void check_against(const MassProperties& mp, const Expected& e, double rel) {
  const double size = std::cbrt(e.volume);
  INFO("volume " << mp.volume << " expected " << e.volume);
  CHECK(std::abs(mp.volume - e.volume) <= rel * e.volume);
  INFO("centroid " << mp.centroid.transpose() << " expected " << e.centroid.transpose());
  CHECK((mp.centroid - e.centroid).norm() <= rel * size);
  INFO("inertia\n" << mp.inertia << "\nexpected\n" << e.inertia);
  CHECK(max_abs(mp.inertia - e.inertia) <= rel * e.inertia.trace());
}

// Independent oracle: midpoint rule over an n x n grid of (x, y) columns, exact 1D union of the
// sphere chords along z (second-order accurate at best: the chord length has a square-root edge).
Expected column_grid(const std::vector<Vec3>& c, const std::vector<double>& r, int n) {
  Vec3 lo = c[0], hi = c[0];
  for (std::size_t i = 0; i < c.size(); ++i) {
    lo = lo.cwiseMin(c[i] - Vec3::Constant(r[i]));
    hi = hi.cwiseMax(c[i] + Vec3::Constant(r[i]));
  }
  const Vec3 ref = 0.5 * (lo + hi);
  const double hx = (hi.x() - lo.x()) / n, hy = (hi.y() - lo.y()) / n;
  double v = 0;
  Vec3 s = Vec3::Zero();
  Mat3 ss = Mat3::Zero();
  std::vector<std::pair<double, double>> chords;
  for (int ix = 0; ix < n; ++ix) {
    for (int iy = 0; iy < n; ++iy) {
      const double x = lo.x() + (ix + 0.5) * hx, y = lo.y() + (iy + 0.5) * hy;
      chords.clear();
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double q = r[i] * r[i] - std::pow(x - c[i].x(), 2) - std::pow(y - c[i].y(), 2);
        if (q > 0) chords.emplace_back(c[i].z() - std::sqrt(q), c[i].z() + std::sqrt(q));
      }
      std::sort(chords.begin(), chords.end());
      double m0 = 0, m1 = 0, m2 = 0, z0 = 0, z1 = 0;
      auto close_chord = [&] {
        const double a = z0 - ref.z(), b = z1 - ref.z();
        m0 += b - a, m1 += (b * b - a * a) / 2, m2 += (b * b * b - a * a * a) / 3;
      };
      for (std::size_t k = 0; k < chords.size(); ++k) {
        if (k > 0 && chords[k].first <= z1) {
          z1 = std::max(z1, chords[k].second);
          continue;
        }
        if (k > 0) close_chord();
        z0 = chords[k].first, z1 = chords[k].second;
      }
      if (!chords.empty()) close_chord();
      const double a = hx * hy, u = x - ref.x(), w = y - ref.y();
      v += a * m0;
      s += a * Vec3(u * m0, w * m0, m1);
      ss += a * (Mat3() << u * u * m0, u * w * m0, u * m1, u * w * m0, w * w * m0, w * m1, u * m1,
                 w * m1, m2)
                    .finished();
    }
  }
  const Vec3 cm = s / v;
  const Mat3 cov = ss - v * cm * cm.transpose();
  return {v, ref + cm, cov.trace() * Mat3::Identity() - cov};
}

// A clump of 30 overlapping pebbles along a random walk (fixed seed, raw mt19937 output).
void random_clump(std::vector<Vec3>& c, std::vector<double>& r) {
  std::mt19937 gen(2024);
  auto uniform = [&] { return gen() / 4294967296.0; };
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < 30; ++i) {
    c.push_back(p);
    r.push_back(0.3 + 0.3 * uniform());
    p += 0.45 * Vec3(uniform() - 0.3, uniform() - 0.5, uniform() - 0.5).normalized();
  }
}

bool same_bits(const MassProperties& a, const MassProperties& b) {
  return std::memcmp(&a.volume, &b.volume, sizeof(double)) == 0 &&
         std::memcmp(a.centroid.data(), b.centroid.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.inertia.data(), b.inertia.data(), 9 * sizeof(double)) == 0 &&
         std::memcmp(a.principal_moments.data(), b.principal_moments.data(), 3 * sizeof(double)) ==
             0 &&
         std::memcmp(a.principal_axes.data(), b.principal_axes.data(), 9 * sizeof(double)) == 0 &&
         std::memcmp(&a.volume_error_bound, &b.volume_error_bound, sizeof(double)) == 0;
}

// Box [-a/2, a/2] x [-b/2, b/2] x [-c/2, c/2] with outward normals, rotated by rot, then shifted.
Soup box_soup(double a, double b, double c, const Mat3& rot, const Vec3& shift) {
  Soup soup = cube_soup(Vec3(-0.5, -0.5, -0.5), 1.0);
  for (auto& tri : soup)
    for (Vec3& p : tri) p = rot * Vec3(a * p.x(), b * p.y(), c * p.z()) + shift;
  return soup;
}

Mat3 test_rotation() {
  return Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
}

}  // namespace

TEST_CASE("union of one sphere: V = 4/3 pi r^3, I = 2/5 m r^2 about its centre", "[unit][mass]") {
  const std::vector<Vec3> c{Vec3(0.3, -0.2, 0.1)};
  const std::vector<double> r{1.7};
  const MassProperties mp = sphere_union_mass_properties(c, r);
  const double v = ball_volume(1.7);
  check_against(mp, {v, c[0], 0.4 * v * 1.7 * 1.7 * Mat3::Identity()}, 1e-8);
  CHECK(std::abs(mp.volume - v) <= mp.volume_error_bound);
  CHECK(mp.volume_error_bound <= 1e-4 * v);
  CHECK(mp.principal_moments.minCoeff() == Approx(0.4 * v * 1.7 * 1.7).epsilon(1e-8));
}

TEST_CASE("union of two overlapping spheres of different radii: V1 + V2 - V_lens, exact moments",
          "[unit][mass]") {
  const double r1 = 1.0, r2 = 0.7, d = 1.2;
  const Vec3 p0(0.2, -0.1, 0.4), n = Vec3(1.0, 2.0, 2.0) / 3.0;
  const std::vector<Vec3> c{p0, p0 + d * n};
  const std::vector<double> r{r1, r2};
  const MassProperties mp = sphere_union_mass_properties(c, r);
  const Expected e = two_sphere_union(p0, n, d, r1, r2);
  // The radical-plane split and the lens formula of MODELS.md c.1 agree.
  CHECK(e.volume ==
        Approx(ball_volume(r1) + ball_volume(r2) - lens_volume(r1, r2, d)).epsilon(1e-13));
  check_against(mp, e, 1e-7);
  CHECK(std::abs(mp.volume - e.volume) <= mp.volume_error_bound);
  // Principal axis of the largest-inertia pair is perpendicular to n; the smallest moment is axial.
  CHECK(std::abs(mp.principal_axes.col(0).dot(n)) == Approx(1.0).epsilon(1e-9));
}

TEST_CASE("union of two overlapping equal spheres: exact inertia about the symmetry axis",
          "[unit][mass]") {
  const double rad = 0.8, d = 0.9;
  // Along x the intersection circle lies in a slice plane; along z it cuts every slice.
  for (const Vec3& n : {Vec3(1.0, 0.0, 0.0), Vec3(0.0, 0.0, 1.0), Vec3(0.0, 0.6, 0.8)}) {
    const std::vector<Vec3> c{-0.5 * d * n, 0.5 * d * n};
    const std::vector<double> r{rad, rad};
    const MassProperties mp = sphere_union_mass_properties(c, r, 1e-6);
    const Expected e = two_sphere_union(-0.5 * d * n, n, d, rad, rad);
    INFO("axis " << n.transpose());
    check_against(mp, e, 1e-8);
    CHECK(e.centroid.norm() < 1e-15);
    const double i_axis = n.dot(e.inertia * n);
    CHECK(n.dot(mp.inertia * n) == Approx(i_axis).epsilon(1e-8));
  }
}

TEST_CASE("union of a dumbbell (two separate spheres): parallel-axis theorem", "[unit][mass]") {
  const double rad = 0.5, half = 1.1;
  const Vec3 n = Vec3(1.0, 2.0, 2.0) / 3.0, mid(1.0, 2.0, 3.0);
  const std::vector<Vec3> c{mid - half * n, mid + half * n};
  const std::vector<double> r{rad, rad};
  const MassProperties mp = sphere_union_mass_properties(c, r);
  const double m1 = ball_volume(rad), i_axis = 2.0 * 0.4 * m1 * rad * rad;
  const double i_perp = i_axis + 2.0 * m1 * half * half;
  check_against(
      mp, {2.0 * m1, mid, i_perp * Mat3::Identity() + (i_axis - i_perp) * n * n.transpose()}, 1e-8);
}

TEST_CASE("union of clumps with triple points agrees with an independent column grid",
          "[unit][mass]") {
  std::vector<Vec3> c{Vec3(0, 0, 0), Vec3(0.9, 0.1, 0.05), Vec3(0.4, 0.75, -0.1)};
  std::vector<double> r{0.6, 0.55, 0.5};
  SECTION("three mutually overlapping spheres") {}
  SECTION("30 pebbles") {
    c.clear(), r.clear();
    random_clump(c, r);
  }
  const MassProperties mp = sphere_union_mass_properties(c, r);
  const Expected grid = column_grid(c, r, 800);
  check_against(mp, grid, 3e-5);  // measured 1e-6 to 4e-6: the grid's error at n = 800
  double naive = 0.0;
  for (double ri : r) naive += ball_volume(ri);
  CHECK(mp.volume < 0.95 * naive);  // the overlaps are really removed
  // The reported error estimate covers the change to a result at tolerance 1e-10.
  const MassProperties fine = sphere_union_mass_properties(c, r, 1e-10);
  CHECK(std::abs(mp.volume - fine.volume) <= mp.volume_error_bound);
  CHECK(mp.volume_error_bound <= 1e-4 * mp.volume);
  CHECK(fine.volume_error_bound <= 1e-10 * fine.volume);
  check_against(mp, {fine.volume, fine.centroid, fine.inertia}, 1e-8);
}

TEST_CASE("union: a rotated clump has the same moments and principal-frame pebbles",
          "[unit][mass]") {
  std::vector<Vec3> c;
  std::vector<double> r;
  random_clump(c, r);
  const Mat3 rot = test_rotation();
  std::vector<Vec3> turned;
  for (const Vec3& p : c) turned.push_back(rot * p + Vec3(5.0, -3.0, 1.0));
  const MassProperties a = sphere_union_mass_properties(c, r, 1e-10);
  const MassProperties b = sphere_union_mass_properties(turned, r, 1e-10);
  CHECK(b.volume == Approx(a.volume).epsilon(1e-10));
  CHECK(max_abs(b.principal_moments - a.principal_moments) <= 1e-9 * a.principal_moments.sum());
  CHECK(max_abs(b.inertia - rot * a.inertia * rot.transpose()) <= 1e-9 * a.inertia.trace());
  // Principal-frame coordinates agree up to the sign of each axis (distinct moments).
  REQUIRE(a.principal_moments[1] - a.principal_moments[0] > 0.01 * a.principal_moments[2]);
  REQUIRE(a.principal_moments[2] - a.principal_moments[1] > 0.01 * a.principal_moments[2]);
  std::vector<Vec3> pa = c, pb = turned;
  to_principal_frame(a, pa);
  to_principal_frame(b, pb);
  for (std::size_t i = 0; i < c.size(); ++i)
    CHECK(max_abs(pa[i].cwiseAbs() - pb[i].cwiseAbs()) <= 1e-7);
  // The clump rebuilt from its principal-frame pebbles has its centroid at the origin and a
  // diagonal inertia tensor.
  const MassProperties m = sphere_union_mass_properties(pa, r, 1e-10);
  CHECK(m.centroid.norm() <= 1e-9);
  CHECK(max_abs(m.inertia - Mat3(a.principal_moments.asDiagonal())) <= 1e-9 * a.inertia.trace());
}

TEST_CASE("union: pebbles inside another pebble and duplicates add nothing", "[unit][mass]") {
  const std::vector<Vec3> c1{Vec3(1, 2, 3)};
  const std::vector<double> r1{0.9};
  const MassProperties alone = sphere_union_mass_properties(c1, r1);
  const std::vector<Vec3> c{Vec3(1, 2, 3), Vec3(1.2, 2.1, 3.0), Vec3(1, 2, 3)};
  const std::vector<double> r{0.9, 0.5, 0.9};
  CHECK(same_bits(sphere_union_mass_properties(c, r), alone));
}

TEST_CASE("union: same input, same bits", "[unit][mass]") {
  std::vector<Vec3> c;
  std::vector<double> r;
  random_clump(c, r);
  CHECK(same_bits(sphere_union_mass_properties(c, r), sphere_union_mass_properties(c, r)));
}

TEST_CASE("union: bad pebbles and tolerances are rejected with the source name", "[unit][mass]") {
  const std::vector<Vec3> c{Vec3(0, 0, 0), Vec3(1, 0, 0)};
  const std::vector<double> r{0.5, 0.5}, negative{0.5, -0.1}, nan{0.5, std::nan("")};
  const std::vector<double> one{0.5};
  CHECK_THAT(input_error_message([&] { sphere_union_mass_properties(c, one, 1e-4, "rock"); }),
             Catch::Contains("rock") && Catch::Contains("radii"));
  CHECK_THAT(input_error_message([&] { sphere_union_mass_properties({}, {}, 1e-4, "rock"); }),
             Catch::Contains("rock"));
  CHECK_THAT(input_error_message([&] { sphere_union_mass_properties(c, negative, 1e-4, "rock"); }),
             Catch::Contains("rock: pebble 2"));
  CHECK_THAT(input_error_message([&] { sphere_union_mass_properties(c, nan, 1e-4, "rock"); }),
             Catch::Contains("rock: pebble 2"));
  CHECK_THAT(input_error_message([&] { sphere_union_mass_properties(c, r, 0.0, "rock"); }),
             Catch::Contains("rock: relative tolerance"));
  CHECK_THAT(input_error_message([&] { sphere_union_mass_properties(c, r, 0.5, "rock"); }),
             Catch::Contains("rock: relative tolerance"));
}

TEST_CASE("polyhedron: unit cube has V = 1, centre (1/2, 1/2, 1/2), I = 1/6", "[unit][mass]") {
  for (const Vec3& origin : {Vec3(0, 0, 0), Vec3(1e3, -2e3, 5e2)}) {
    const MassProperties mp =
        polyhedron_mass_properties(build_tri_mesh(cube_soup(origin, 1.0), "cube"));
    INFO("origin " << origin.transpose());
    CHECK(mp.volume == Approx(1.0).epsilon(1e-14));
    CHECK((mp.centroid - origin - Vec3::Constant(0.5)).norm() <= 1e-13 * (1.0 + origin.norm()));
    CHECK(max_abs(mp.inertia - Mat3::Identity() / 6.0) <= 1e-14);
    CHECK(mp.volume_error_bound == 0.0);
  }
}

TEST_CASE("polyhedron: rotated a x b x c box has moments m (b^2 + c^2) / 12 along the rotation",
          "[unit][mass]") {
  const double a = 1.0, b = 2.0, c = 3.0, m = a * b * c;
  const Mat3 rot = test_rotation();
  const Vec3 shift(0.3, -1.0, 2.0);
  const MassProperties mp =
      polyhedron_mass_properties(build_tri_mesh(box_soup(a, b, c, rot, shift), "box"));
  CHECK(mp.volume == Approx(m).epsilon(1e-14));
  CHECK((mp.centroid - shift).norm() <= 1e-14);
  const Vec3 body(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12);
  CHECK(max_abs(mp.inertia - rot * body.asDiagonal() * rot.transpose()) <= 1e-13);
  // Ascending: the smallest moment is about the longest side (c).
  CHECK(max_abs(mp.principal_moments - Vec3(body[2], body[1], body[0])) <= 1e-13);
  for (int k = 0; k < 3; ++k)
    CHECK(std::abs(mp.principal_axes.col(k).dot(rot.col(2 - k))) == Approx(1.0).epsilon(1e-13));
  CHECK(mp.principal_axes.determinant() == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("polyhedron: corner tetrahedron, int x^2 = 1/60 and int xy = 1/120 about the corner",
          "[unit][mass]") {
  const Vec3 o(0, 0, 0), ex(1, 0, 0), ey(0, 1, 0), ez(0, 0, 1);
  const Soup soup{{o, ey, ex}, {o, ex, ez}, {o, ez, ey}, {ex, ey, ez}};
  const MassProperties mp = polyhedron_mass_properties(build_tri_mesh(soup, "tet"));
  CHECK(mp.volume == Approx(1.0 / 6.0).epsilon(1e-15));
  CHECK((mp.centroid - Vec3::Constant(0.25)).norm() <= 1e-15);
  // Covariance about the centroid: 1/60 - V/16 = 1/160 on the diagonal, 1/120 - V/16 = -1/480 off
  // it; I = tr(C') 1 - C': 1/80 on the diagonal, +1/480 off it.
  Mat3 expected = Mat3::Constant(1.0 / 480.0);
  expected.diagonal().setConstant(1.0 / 80.0);
  CHECK(max_abs(mp.inertia - expected) <= 1e-16);
  CHECK(max_abs(mp.principal_moments - Vec3(1.0 / 96, 1.0 / 96, 1.0 / 60)) <= 1e-16);
  CHECK(std::abs(mp.principal_axes.col(2).sum()) == Approx(std::sqrt(3.0)).epsilon(1e-15));
}

TEST_CASE("polyhedron: inward-oriented or open meshes are rejected with the source name",
          "[unit][mass]") {
  Soup flipped = cube_soup(Vec3(0, 0, 0), 1.0);
  for (auto& tri : flipped) std::swap(tri[1], tri[2]);
  const TriMesh inward = build_tri_mesh(flipped, "inward.stl");
  REQUIRE(is_closed(inward));
  CHECK_THAT(input_error_message([&] { polyhedron_mass_properties(inward); }),
             Catch::Contains("inward.stl") && Catch::Contains("outward"));
  Soup open = cube_soup(Vec3(0, 0, 0), 1.0);
  open.pop_back();
  const TriMesh holed = build_tri_mesh(open, "holed.stl");
  CHECK_THAT(input_error_message([&] { polyhedron_mass_properties(holed); }),
             Catch::Contains("holed.stl") && Catch::Contains("not closed"));
}

TEST_CASE("principal frame: a rotated box comes out axis-aligned, canonical and repeatable",
          "[unit][mass]") {
  const double a = 1.0, b = 2.0, c = 3.0;
  const Mat3 rot = test_rotation();
  const Vec3 shift(0.3, -1.0, 2.0);
  const TriMesh mesh = build_tri_mesh(box_soup(a, b, c, rot, shift), "box");
  const MassProperties mp = polyhedron_mass_properties(mesh);
  std::vector<Vec3> corners = mesh.vertices;
  REQUIRE(corners.size() == 8);
  to_principal_frame(mp, corners);
  for (const Vec3& p : corners) CHECK(max_abs(p.cwiseAbs() - Vec3(c / 2, b / 2, a / 2)) <= 1e-13);
  for (int k = 0; k < 2; ++k) {
    Eigen::Index largest = 0;
    mp.principal_axes.col(k).cwiseAbs().maxCoeff(&largest);
    CHECK(mp.principal_axes(largest, k) > 0.0);
  }
  CHECK(max_abs(mp.principal_axes.transpose() * mp.principal_axes - Mat3::Identity()) <= 1e-15);
  // Same input, same bits; to_principal_frame twice gives the same points.
  CHECK(same_bits(mp, polyhedron_mass_properties(mesh)));
  std::vector<Vec3> again = mesh.vertices;
  to_principal_frame(mp, again);
  for (std::size_t i = 0; i < corners.size(); ++i)
    CHECK(std::memcmp(corners[i].data(), again[i].data(), 3 * sizeof(double)) == 0);
}
