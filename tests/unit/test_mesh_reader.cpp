// STL (ASCII, binary) and OBJ readers: round trips through files written here, format detection,
// and the messages for bad files (file name plus line or byte offset).
#include <unistd.h>

#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "core/errors.hpp"
#include "core/tri_mesh.hpp"
#include "io/mesh_reader.hpp"
#include "support/test_helpers.hpp"

using dem::core::InputError;
using dem::core::Vec3;
using dem::io::TriangleSoup;
namespace fs = std::filesystem;

namespace {

using dem::testing::scratch_dir;
using dem::testing::input_error_message;

std::string write_file(const std::string& name, const std::string& bytes) {
  const fs::path path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  return path.string();
}

const TriangleSoup& sample_soup() {
  static const TriangleSoup soup = {
      {Vec3(0.1, 0.2, 0.3), Vec3(1.0 / 3.0, -2.5e-3, 7.0), Vec3(-1e5, 4.25, 0.0)},
      {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)},
      {Vec3(2.0, 3.0, 4.0), Vec3(1e-7, -8.0, 9.5), Vec3(3.14159, 2.71828, 1.41421)}};
  return soup;
}

std::string ascii_stl(const TriangleSoup& soup) {
  std::ostringstream out;
  out << std::setprecision(17) << "solid sample part\n";
  for (const auto& tri : soup) {
    out << "  facet normal 0 0 1\n    outer loop\n";
    for (const Vec3& v : tri)
      out << "      vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid sample part\n";
  return out.str();
}

void put_u32(std::string& bytes, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));
}

std::string binary_stl(const TriangleSoup& soup, const std::string& header) {
  std::string bytes = header;
  bytes.resize(80, '\0');
  put_u32(bytes, static_cast<std::uint32_t>(soup.size()));
  for (const auto& tri : soup) {
    for (int k = 0; k < 3; ++k) put_u32(bytes, std::bit_cast<std::uint32_t>(0.0f));  // normal
    for (const Vec3& v : tri)
      for (int k = 0; k < 3; ++k) put_u32(bytes, std::bit_cast<std::uint32_t>(float(v[k])));
    bytes.append(2, '\0');  // attribute byte count
  }
  return bytes;
}

}  // namespace

TEST_CASE("ASCII STL round trip keeps every coordinate", "[unit][mesh]") {
  const std::string path = write_file("ascii.stl", ascii_stl(sample_soup()));
  const TriangleSoup read = dem::io::read_stl(path);
  REQUIRE(read.size() == sample_soup().size());
  for (std::size_t t = 0; t < read.size(); ++t)
    for (int c = 0; c < 3; ++c) CHECK(read[t][c] == sample_soup()[t][c]);
}

TEST_CASE("binary STL round trip keeps every float32 coordinate", "[unit][mesh]") {
  for (const std::string header : {"binary written by a test", "solid but really binary"}) {
    INFO("header: " << header);
    const std::string path = write_file("binary.stl", binary_stl(sample_soup(), header));
    const TriangleSoup read = dem::io::read_stl(path);
    REQUIRE(read.size() == sample_soup().size());
    for (std::size_t t = 0; t < read.size(); ++t)
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k)
          CHECK(read[t][c][k] == static_cast<double>(static_cast<float>(sample_soup()[t][c][k])));
  }
}

TEST_CASE("a truncated binary STL names the file, the triangle and the byte offset",
          "[unit][mesh]") {
  for (const std::string header : {"plain header", "solid header"}) {
    INFO("header: " << header);
    std::string bytes = binary_stl(sample_soup(), header);
    bytes.resize(bytes.size() - 20);  // third record cut short
    const std::string path = write_file("truncated.stl", bytes);
    const std::string message = input_error_message([&] { dem::io::read_stl(path); });
    CHECK_THAT(message, Catch::Contains(path) && Catch::Contains("truncated") &&
                            Catch::Contains("triangle 3 at byte offset 184"));
  }
  std::string empty_count = binary_stl({}, "no triangles");
  CHECK_THAT(input_error_message([&] { dem::io::read_stl(write_file("zero.stl", empty_count)); }),
             Catch::Contains("zero.stl") && Catch::Contains("0 triangles"));
}

TEST_CASE("malformed ASCII STL is reported with file and line", "[unit][mesh]") {
  const std::string bad_number =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 1.0 abc 2.0\nvertex 0 1 0\n"
      "vertex 0 0 1\nendloop\nendfacet\nendsolid s\n";
  const std::string path = write_file("bad_number.stl", bad_number);
  CHECK_THAT(input_error_message([&] { dem::io::read_stl(path); }),
             Catch::Contains(path + ":4:") && Catch::Contains("'abc'"));
  const std::string two_vertices =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nendsolid s\n";
  const std::string path2 = write_file("two.stl", two_vertices);
  CHECK_THAT(input_error_message([&] { dem::io::read_stl(path2); }),
             Catch::Contains(path2 + ":6:") && Catch::Contains("2 vertices, expected 3"));
  std::string cut = ascii_stl(sample_soup());
  cut.resize(cut.rfind("endsolid"));
  const std::string path3 = write_file("cut.stl", cut);
  CHECK_THAT(input_error_message([&] { dem::io::read_stl(path3); }),
             Catch::Contains(path3) && Catch::Contains("'endsolid'"));
  const std::string path4 = write_file("word.stl", "solid s\nfacet normal 0 0 1\nouter lop\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_stl(path4); }),
             Catch::Contains(path4 + ":3:") && Catch::Contains("found 'lop', expected 'loop'"));
  const std::string path5 = write_file("nofacet.stl", "solid s\nendsolid s\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_stl(path5); }),
             Catch::Contains(path5) && Catch::Contains("without any facet"));
}

TEST_CASE("missing, empty and unknown mesh files are reported", "[unit][mesh]") {
  const std::string missing = (scratch_dir() / "missing.stl").string();
  CHECK_THAT(input_error_message([&] { dem::io::read_triangle_mesh(missing); }),
             Catch::Contains(missing) && Catch::Contains("no such file"));
  const std::string empty = write_file("empty.obj", "");
  CHECK_THAT(input_error_message([&] { dem::io::read_triangle_mesh(empty); }),
             Catch::Contains(empty) && Catch::Contains("empty"));
  const std::string ply = write_file("part.ply", "ply\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_triangle_mesh(ply); }),
             Catch::Contains(ply) && Catch::Contains("'.ply'"));
  const std::string tiny = write_file("tiny.stl", "abc");
  CHECK_THAT(input_error_message([&] { dem::io::read_stl(tiny); }),
             Catch::Contains(tiny) && Catch::Contains("solid"));
}

TEST_CASE("OBJ faces are fan-triangulated with positive and negative indices", "[unit][mesh]") {
  const std::string text =
      "# a quad and a pentagon\nmtllib none.mtl\no part\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
      "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
      "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0.5 1.5 1\nv 0 1 1\n"
      "usemtl x\ns off\nf -5//1 -4//1 -3//1 -2//1 -1//1   # pentagon\n";
  const std::string path = write_file("shapes.OBJ", text);
  const TriangleSoup soup = dem::io::read_triangle_mesh(path);
  REQUIRE(soup.size() == 5);
  CHECK(soup[0][0] == Vec3(0, 0, 0));
  CHECK(soup[0][1] == Vec3(1, 0, 0));
  CHECK(soup[0][2] == Vec3(1, 1, 0));
  CHECK(soup[1][0] == Vec3(0, 0, 0));
  CHECK(soup[1][1] == Vec3(1, 1, 0));
  CHECK(soup[1][2] == Vec3(0, 1, 0));
  CHECK(soup[2][0] == Vec3(0, 0, 1));
  CHECK(soup[4][1] == Vec3(0.5, 1.5, 1));
  CHECK(soup[4][2] == Vec3(0, 1, 1));
}

TEST_CASE("bad OBJ files are reported with file and line", "[unit][mesh]") {
  const std::string range = write_file("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 7\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_obj(range); }),
             Catch::Contains(range + ":5:") && Catch::Contains("out of range"));
  const std::string back = write_file("back.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_obj(back); }),
             Catch::Contains(back + ":3:") && Catch::Contains("out of range"));
  const std::string number = write_file("number.obj", "v 0 0 0\nv 1 x 0\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_obj(number); }),
             Catch::Contains(number + ":2:") && Catch::Contains("'x'"));
  const std::string small = write_file("small.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_obj(small); }),
             Catch::Contains(small + ":3:") && Catch::Contains("expected at least 3"));
  const std::string zero = write_file("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_obj(zero); }),
             Catch::Contains(zero + ":4:") && Catch::Contains("'0'"));
  const std::string none = write_file("none.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  CHECK_THAT(input_error_message([&] { dem::io::read_obj(none); }),
             Catch::Contains(none) && Catch::Contains("no faces"));
}

TEST_CASE("a cube read from STL builds a closed mesh of the right volume", "[unit][mesh]") {
  TriangleSoup cube;
  const double s = 0.5;
  const Vec3 x(s, 0, 0), y(0, s, 0), z(0, 0, s), o(0, 0, 0);
  const auto quad = [&](const Vec3& p, const Vec3& u, const Vec3& v) {
    cube.push_back({p, p + u, p + u + v});
    cube.push_back({p, p + u + v, p + v});
  };
  quad(o + z, x, y);  // outward normals: +z, -z, +x, -x, +y, -y
  quad(o, y, x);
  quad(o + x, y, z);
  quad(o, z, y);
  quad(o + y, z, x);
  quad(o, x, z);
  const std::string path = write_file("cube.Stl", binary_stl(cube, "solid cube"));
  const auto mesh = dem::core::build_tri_mesh(dem::io::read_triangle_mesh(path), path);
  CHECK(mesh.triangles.size() == 12);
  CHECK(mesh.vertices.size() == 8);
  CHECK(dem::core::is_closed(mesh));
  CHECK(dem::core::signed_volume(mesh) == Approx(0.125).epsilon(1e-14));
}
