// Triangle-mesh walls: building (welding, topology, bad input), closest point, and the
// sphere-mesh contact rules (each face / edge / vertex once, no bump at flat seams).
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "core/errors.hpp"
#include "core/tri_mesh.hpp"
#include "support/mesh_shapes.hpp"
#include "support/test_helpers.hpp"

using namespace dem::core;

namespace {

using dem::testing::input_error_message;

using dem::testing::Soup;
using dem::testing::add_quad;
using dem::testing::cube_soup;


std::vector<MeshContact> contacts_of(const TriMesh& mesh, const Vec3& centre, double radius,
                                     double reach = 0.0, std::size_t capacity = 16) {
  std::vector<int> all(mesh.triangles.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<MeshContact> out(capacity);
  const int n = resolve_mesh_contacts(mesh, all, centre, radius, out, reach);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

void check_vec(const Vec3& actual, const Vec3& expected, double tolerance) {
  INFO("actual " << actual.transpose() << ", expected " << expected.transpose());
  CHECK((actual - expected).cwiseAbs().maxCoeff() <= tolerance);
}

const TriMesh& single_triangle() {
  static const TriMesh mesh =
      build_tri_mesh({{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}}, "single");
  return mesh;
}

}  // namespace

TEST_CASE("sphere over a triangle's interior touches the face along its normal", "[unit][mesh]") {
  const TriMesh& mesh = single_triangle();
  const auto contacts = contacts_of(mesh, Vec3(0.25, 0.25, 0.5), 0.6);
  REQUIRE(contacts.size() == 1);
  CHECK(contacts[0].feature.kind == kFaceFeature);
  CHECK(contacts[0].feature.index == 0);
  check_vec(contacts[0].point, Vec3(0.25, 0.25, 0.0), 1e-15);
  check_vec(contacts[0].normal, Vec3(0, 0, 1), 1e-15);
  CHECK(contacts[0].gap == Approx(-0.1).margin(1e-15));
  // Two-sided: from below the normal flips.
  const auto below = contacts_of(mesh, Vec3(0.25, 0.25, -0.5), 0.6);
  REQUIRE(below.size() == 1);
  check_vec(below[0].normal, Vec3(0, 0, -1), 1e-15);
}

TEST_CASE("sphere beside an edge gets the normal from the edge point", "[unit][mesh]") {
  const TriMesh& mesh = single_triangle();
  const auto contacts = contacts_of(mesh, Vec3(0.5, -0.3, 0.4), 0.6);
  REQUIRE(contacts.size() == 1);
  REQUIRE(contacts[0].feature.kind == kEdgeFeature);
  CHECK(mesh.edges[contacts[0].feature.index] == std::array<int, 2>{0, 1});
  check_vec(contacts[0].point, Vec3(0.5, 0, 0), 1e-15);
  check_vec(contacts[0].normal, Vec3(0, -0.6, 0.8), 1e-15);
  CHECK(contacts[0].gap == Approx(0.5 - 0.6).margin(1e-15));
  // The hypotenuse: closest point (0.5, 0.5, 0), distance 0.3 sqrt(2).
  const auto hyp = contacts_of(mesh, Vec3(0.8, 0.8, 0.0), 0.5);
  REQUIRE(hyp.size() == 1);
  REQUIRE(hyp[0].feature.kind == kEdgeFeature);
  CHECK(mesh.edges[hyp[0].feature.index] == std::array<int, 2>{1, 2});
  check_vec(hyp[0].point, Vec3(0.5, 0.5, 0), 1e-15);
  check_vec(hyp[0].normal, Vec3(1, 1, 0).normalized(), 1e-15);
  CHECK(hyp[0].gap == Approx(0.3 * std::sqrt(2.0) - 0.5).margin(1e-15));
}

TEST_CASE("sphere beyond a corner gets the normal from the vertex", "[unit][mesh]") {
  const TriMesh& mesh = single_triangle();
  const auto contacts = contacts_of(mesh, Vec3(-0.2, -0.2, 0.1), 0.5);
  REQUIRE(contacts.size() == 1);
  CHECK(contacts[0].feature.kind == kVertexFeature);
  CHECK(contacts[0].feature.index == 0);
  check_vec(contacts[0].point, Vec3(0, 0, 0), 0.0);
  check_vec(contacts[0].normal, Vec3(-2, -2, 1) / 3.0, 1e-15);
  CHECK(contacts[0].gap == Approx(0.3 - 0.5).margin(1e-15));
  const auto at_c = contacts_of(mesh, Vec3(-0.1, 1.2, 0.0), 0.3);
  REQUIRE(at_c.size() == 1);
  CHECK(at_c[0].feature.kind == kVertexFeature);
  CHECK(at_c[0].feature.index == 2);
  CHECK(at_c[0].gap == Approx(std::sqrt(0.05) - 0.3).margin(1e-15));
  CHECK(contacts_of(mesh, Vec3(-0.2, -0.2, 0.1), 0.29).empty());  // gap > 0: no contact
}

TEST_CASE("closest point on a triangle matches dense sampling and its region", "[unit][mesh]") {
  const Vec3 a(0.1, -0.2, 0.3), b(1.3, 0.2, -0.1), c(0.4, 0.9, 0.6);
  const TriMesh mesh = build_tri_mesh({{a, b, c}}, "oblique");
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coord(-1.0, 2.0);
  constexpr int kSteps = 300;
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    TriangleFeature feature;
    const Vec3 q = closest_point_on_triangle(mesh, 0, p, &feature);
    double sampled = 1e300;
    for (int i = 0; i <= kSteps; ++i)
      for (int j = 0; i + j <= kSteps; ++j) {
        const Vec3 s = a + (b - a) * (double(i) / kSteps) + (c - a) * (double(j) / kSteps);
        sampled = std::min(sampled, (p - s).norm());
      }
    CHECK((p - q).norm() <= sampled + 1e-12);
    CHECK(std::abs(mesh.normals[0].dot(q - a)) < 1e-12);  // q lies in the plane
    if (feature.kind == kVertexFeature) {
      CHECK((q - mesh.vertices[feature.index]).norm() == 0.0);
    } else if (feature.kind == kEdgeFeature) {
      const auto& e = mesh.edges[feature.index];
      const Vec3 u = mesh.vertices[e[0]], w = mesh.vertices[e[1]];
      CHECK((q - u).cross(w - u).norm() < 1e-12);  // on the edge's line
      CHECK((q - u).dot(w - u) >= -1e-12);         // between its ends
      CHECK((q - w).dot(u - w) >= -1e-12);
      CHECK(std::abs((p - q).dot(w - u)) < 1e-12);  // p - q normal to the edge
    } else {
      CHECK((p - q).cross(mesh.normals[0]).norm() < 1e-12);  // p - q along the face normal
    }
  }
}

TEST_CASE("sphere rolling across the seam of a flat two-triangle plate feels no bump",
          "[unit][mesh]") {
  Soup soup;
  add_quad(soup, Vec3(0, 0, 0), Vec3::UnitX(), Vec3::UnitY());  // seam on the diagonal x = y
  const TriMesh mesh = build_tri_mesh(soup, "plate");
  REQUIRE(mesh.edges.size() == 5);
  const double height = 0.1, radius = 0.15;
  std::vector<Vec3> path;
  for (int i = 0; i <= 600; ++i) path.emplace_back(0.3 + 0.001 * i, 0.6, height);  // across
  for (int i = 0; i <= 400; ++i) path.emplace_back(0.3 + 0.001 * i, 0.3 + 0.001 * i, height);
  for (double eps : {0.0, 1e-17, -1e-17, 1e-15, -1e-15, 1e-12, -1e-12})
    path.emplace_back(0.5 + eps, 0.5, height);  // on and just beside the seam
  for (const Vec3& centre : path) {
    INFO("centre " << centre.transpose());
    const auto contacts = contacts_of(mesh, centre, radius);
    REQUIRE(contacts.size() == 1);
    check_vec(contacts[0].normal, Vec3(0, 0, 1), 1e-12);
    CHECK(std::abs(contacts[0].gap - (height - radius)) <= 1e-12);
    check_vec(contacts[0].point, Vec3(centre.x(), centre.y(), 0.0), 1e-12);
    // The broad phase gives the same answer as the full candidate list.
    const auto near = triangles_near(mesh, centre, radius);
    std::vector<MeshContact> out(4);
    REQUIRE(resolve_mesh_contacts(mesh, near, centre, radius, out) == 1);
    CHECK(out[0].gap == contacts[0].gap);
  }
}

TEST_CASE("sphere over a vertex shared by four coplanar triangles has one contact",
          "[unit][mesh]") {
  const Vec3 o(0, 0, 0);
  const std::array<Vec3, 4> rim = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)};
  Soup soup;
  for (int k = 0; k < 4; ++k) soup.push_back({o, rim[k], rim[(k + 1) % 4]});
  const TriMesh mesh = build_tri_mesh(soup, "fan");
  REQUIRE(mesh.vertices.size() == 5);
  REQUIRE(vertex_triangles(mesh, 0).size() == 4);
  const double height = 0.05, radius = 0.08;
  for (double dx : {0.0, 1e-15, -1e-9, 0.01, -0.02})
    for (double dy : {0.0, 1e-15, -1e-12, 0.003, -0.01}) {
      const Vec3 centre(dx, dy, height);
      INFO("centre " << centre.transpose());
      const auto contacts = contacts_of(mesh, centre, radius);
      REQUIRE(contacts.size() == 1);
      check_vec(contacts[0].normal, Vec3(0, 0, 1), 1e-12);
      CHECK(std::abs(contacts[0].gap - (height - radius)) <= 1e-12);
    }
}

TEST_CASE("a cube mesh is closed and encloses its volume", "[unit][mesh]") {
  const Soup soup = cube_soup(Vec3(0.5, -1.0, 3.0), 2.0);
  const TriMesh mesh = build_tri_mesh(soup, "cube");
  CHECK(mesh.vertices.size() == 8);
  CHECK(mesh.edges.size() == 18);
  CHECK(non_manifold_edge_count(mesh) == 0);
  CHECK(is_closed(mesh));
  CHECK(signed_volume(mesh) == Approx(8.0).epsilon(1e-14));
  check_vec(mesh.box_min, Vec3(0.5, -1.0, 3.0), 0.0);
  check_vec(mesh.box_max, Vec3(2.5, 1.0, 5.0), 0.0);
  for (int t = 0; t < 12; ++t) {  // outward normals
    const Vec3 centroid =
        (mesh.vertices[mesh.triangles[t][0]] + mesh.vertices[mesh.triangles[t][1]] +
         mesh.vertices[mesh.triangles[t][2]]) /
        3.0;
    CHECK(mesh.normals[t].dot(centroid - Vec3(1.5, 0.0, 4.0)) > 0.0);
  }
  Soup inverted = soup;
  for (auto& tri : inverted) std::swap(tri[1], tri[2]);
  const TriMesh inside_out = build_tri_mesh(inverted, "inverted");
  CHECK(is_closed(inside_out));
  CHECK(signed_volume(inside_out) == Approx(-8.0).epsilon(1e-14));
  Soup one_flipped = soup;
  std::swap(one_flipped[3][1], one_flipped[3][2]);
  CHECK_FALSE(is_closed(build_tri_mesh(one_flipped, "flipped")));
  Soup open = soup;
  open.pop_back();
  CHECK_FALSE(is_closed(build_tri_mesh(open, "open")));
}

TEST_CASE("a sphere on a convex cube edge or corner has one contact", "[unit][mesh]") {
  const TriMesh mesh = build_tri_mesh(cube_soup(Vec3(0, 0, 0), 1.0), "cube");
  const auto edge = contacts_of(mesh, Vec3(0.5, -0.1, 1.1), 0.2);
  REQUIRE(edge.size() == 1);
  REQUIRE(edge[0].feature.kind == kEdgeFeature);
  const auto& ends = mesh.edges[edge[0].feature.index];
  CHECK(mesh.vertices[ends[0]].y() == 0.0);
  CHECK(mesh.vertices[ends[1]].y() == 0.0);
  CHECK(mesh.vertices[ends[0]].z() == 1.0);
  CHECK(mesh.vertices[ends[1]].z() == 1.0);
  check_vec(edge[0].point, Vec3(0.5, 0, 1), 1e-15);
  check_vec(edge[0].normal, Vec3(0, -1, 1).normalized(), 1e-15);
  CHECK(edge[0].gap == Approx(std::sqrt(0.02) - 0.2).margin(1e-15));
  const auto corner = contacts_of(mesh, Vec3(1.1, 1.1, 1.1), 0.2);
  REQUIRE(corner.size() == 1);
  CHECK(corner[0].feature.kind == kVertexFeature);
  check_vec(corner[0].normal, Vec3(1, 1, 1).normalized(), 1e-15);
  CHECK(corner[0].gap == Approx(std::sqrt(0.03) - 0.2).margin(1e-15));
  const auto face = contacts_of(mesh, Vec3(0.3, 0.6, 1.1), 0.2);
  REQUIRE(face.size() == 1);
  CHECK(face[0].feature.kind == kFaceFeature);
  CHECK(face[0].gap == Approx(-0.1).margin(1e-15));
}

TEST_CASE("a sphere in a concave corner touches both faces", "[unit][mesh]") {
  Soup soup;
  add_quad(soup, Vec3(0, 0, 0), Vec3::UnitX(), Vec3::UnitY());  // floor z = 0
  add_quad(soup, Vec3(0, 0, 0), Vec3::UnitY(), Vec3::UnitZ());  // wall x = 0
  const TriMesh mesh = build_tri_mesh(soup, "corner");
  CHECK(mesh.vertices.size() == 6);
  const Vec3 centre(0.12, 0.4, 0.1);
  const auto contacts = contacts_of(mesh, centre, 0.15);
  REQUIRE(contacts.size() == 2);
  CHECK(contacts[0].feature.kind == kFaceFeature);
  CHECK(contacts[1].feature.kind == kFaceFeature);
  CHECK(contacts[0].feature.index == 1);  // floor triangle holding (0.12, 0.4)
  CHECK(contacts[1].feature.index == 2);  // wall triangle holding (y, z) = (0.4, 0.1)
  check_vec(contacts[0].normal, Vec3(0, 0, 1), 1e-15);
  check_vec(contacts[1].normal, Vec3(1, 0, 0), 1e-15);
  check_vec(contacts[0].point, Vec3(0.12, 0.4, 0), 1e-15);
  check_vec(contacts[1].point, Vec3(0, 0.4, 0.1), 1e-15);
  CHECK(contacts[0].gap == Approx(-0.05).margin(1e-15));
  CHECK(contacts[1].gap == Approx(-0.03).margin(1e-15));
  const auto deepest = contacts_of(mesh, centre, 0.15, 0.0, 1);  // room for one: the deepest
  REQUIRE(deepest.size() == 1);
  CHECK(deepest[0].feature.index == 1);
}

TEST_CASE("mesh contacts do not depend on candidate order or duplicates", "[unit][mesh]") {
  const TriMesh mesh = build_tri_mesh(cube_soup(Vec3(0, 0, 0), 1.0), "cube");
  const Vec3 centre(0.5, 0.5, 0.05);  // inside, over the bottom face's diagonal
  const std::vector<int> forward = triangles_near(mesh, centre, 0.2);
  std::vector<int> scrambled(forward.rbegin(), forward.rend());
  scrambled.insert(scrambled.end(), forward.begin(), forward.end());
  std::vector<MeshContact> a(8), b(8);
  const int na = resolve_mesh_contacts(mesh, forward, centre, 0.2, a);
  const int nb = resolve_mesh_contacts(mesh, scrambled, centre, 0.2, b);
  REQUIRE(na == 1);
  REQUIRE(nb == 1);
  CHECK(a[0].feature.kind == b[0].feature.kind);
  CHECK(a[0].feature.index == b[0].feature.index);
  CHECK(a[0].gap == b[0].gap);
  check_vec(a[0].normal, Vec3(0, 0, 1), 1e-15);  // from the surface towards the centre
  CHECK(a[0].gap == Approx(0.05 - 0.2).margin(1e-15));
}

TEST_CASE("coincident duplicate triangles give one contact", "[unit][mesh]") {
  const std::array<Vec3, 3> tri = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const TriMesh mesh = build_tri_mesh({tri, tri}, "doubled");
  CHECK(mesh.vertices.size() == 3);
  CHECK(edge_triangles(mesh, 0).size() == 2);
  CHECK_FALSE(is_closed(mesh));  // both run the edges the same way
  CHECK(contacts_of(mesh, Vec3(0.2, 0.2, 0.1), 0.2).size() == 1);
}

TEST_CASE("reach returns near contacts with a positive gap", "[unit][mesh]") {
  const TriMesh& mesh = single_triangle();
  const Vec3 centre(0.25, 0.25, 0.25);
  CHECK(contacts_of(mesh, centre, 0.2).empty());
  const auto near = contacts_of(mesh, centre, 0.2, 0.1);
  REQUIRE(near.size() == 1);
  CHECK(near[0].gap == Approx(0.05).margin(1e-15));
}

TEST_CASE("translate moves the mesh and its contacts rigidly", "[unit][mesh]") {
  TriMesh mesh = build_tri_mesh(cube_soup(Vec3(0, 0, 0), 1.0), "cube");
  const Vec3 shift(0.25, -0.5, 2.0);
  translate(mesh, shift);
  check_vec(mesh.box_min, shift, 0.0);
  check_vec(mesh.box_max, Vec3(1, 1, 1) + shift, 1e-15);
  CHECK(signed_volume(mesh) == Approx(1.0).epsilon(1e-14));
  const auto contacts = contacts_of(mesh, Vec3(1.1, 1.1, 1.1) + shift, 0.2);
  REQUIRE(contacts.size() == 1);
  check_vec(contacts[0].point, Vec3(1, 1, 1) + shift, 1e-15);
  CHECK(contacts[0].gap == Approx(std::sqrt(0.03) - 0.2).margin(1e-14));
}

TEST_CASE("triangles_near keeps every triangle within the distance", "[unit][mesh]") {
  const TriMesh mesh = build_tri_mesh(cube_soup(Vec3(0, 0, 0), 1.0), "cube");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-0.5, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    const double distance = 0.3;
    const std::vector<int> near = triangles_near(mesh, p, distance);
    CHECK(std::is_sorted(near.begin(), near.end()));
    for (int t = 0; t < 12; ++t) {
      const double d = (p - closest_point_on_triangle(mesh, t, p, nullptr)).norm();
      const bool listed = std::find(near.begin(), near.end(), t) != near.end();
      if (d <= distance) CHECK(listed);
    }
  }
  CHECK(triangles_near(mesh, Vec3(5, 5, 5), 1.0).empty());
}

TEST_CASE("welding merges vertices within the tolerance only", "[unit][mesh]") {
  Soup soup = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)},
               {Vec3(1e-12, 0, 0), Vec3(1, 1, 1e-12), Vec3(0, 1, 0)}};
  const TriMesh welded = build_tri_mesh(soup, "seam");
  CHECK(welded.vertices.size() == 4);
  CHECK(welded.triangles[1][0] == 0);
  CHECK(welded.triangles[1][1] == 2);
  check_vec(welded.vertices[0], Vec3(0, 0, 0), 0.0);  // the first occurrence is kept
  soup[1][0] = Vec3(1e-6, 0, 0);
  CHECK(build_tri_mesh(soup, "gap").vertices.size() == 5);
  const TriMesh three = build_tri_mesh({{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                                        {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0)},
                                        {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)}},
                                       "fin");
  CHECK(non_manifold_edge_count(three) == 1);
  CHECK_FALSE(is_closed(three));
}

TEST_CASE("bad triangles are reported with the source and the triangle number", "[unit][mesh]") {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const std::string collinear = input_error_message([&] {
    build_tri_mesh({{a, b, c}, {a, b, Vec3(2, 0, 0)}}, "plate.stl");
  });
  CHECK_THAT(collinear, Catch::Contains("plate.stl") && Catch::Contains("triangle 2") &&
                            Catch::Contains("degenerate"));
  const std::string welded = input_error_message([&] {
    build_tri_mesh({{a, b, c}, {a, b, c}, {a, Vec3(1e-13, 0, 0), c}}, "w.obj");
  });
  CHECK_THAT(welded, Catch::Contains("w.obj") && Catch::Contains("triangle 3"));
  const std::string nan = input_error_message([&] {
    build_tri_mesh({{a, b, Vec3(0, std::nan(""), 0)}}, "n.stl");
  });
  CHECK_THAT(nan, Catch::Contains("n.stl") && Catch::Contains("triangle 1"));
  CHECK_THAT(input_error_message([&] { build_tri_mesh({}, "none.stl"); }),
             Catch::Contains("none.stl") && Catch::Contains("no triangles"));
}
