#include "io/stl_writer.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/errors.hpp"

namespace dem::io {
namespace {

using core::InputError;
using core::str;
using core::Vec3;

std::string solid_name(const std::string& name) {
  std::string out = name;
  for (char& ch : out) {
    const auto u = static_cast<unsigned char>(ch);
    if (std::isspace(u) || std::iscntrl(u)) ch = '_';
  }
  return out.empty() ? std::string("mesh") : out;
}

class NumberFormat {
 public:
  explicit NumberFormat(int digits) : digits_(digits) {}
  // Appends " x y z".
  void append(std::string& line, const Vec3& v) const {
    for (int k = 0; k < 3; ++k) {
      std::array<char, 64> buf;
      const auto result = digits_ == 0 ? std::to_chars(buf.data(), buf.data() + buf.size(), v[k])
                                       : std::to_chars(buf.data(), buf.data() + buf.size(), v[k],
                                                       std::chars_format::general, digits_);
      DEM_CHECK(result.ec == std::errc(), "to_chars into 64 characters");
      line.push_back(' ');
      line.append(buf.data(), result.ptr);
    }
  }

 private:
  int digits_;
};

void check_soup(const std::string& path, const TriangleSoup& soup, int significant_digits) {
  if (significant_digits < 0 || significant_digits > 17)
    throw InputError(str("STL file '", path, "': significant_digits = ", significant_digits,
                         ", expected 0 (shortest exact) or 1..17"));
  if (soup.empty())
    throw InputError(str("STL file '", path, "': no triangles to write, expected at least one"));
  for (std::size_t t = 0; t < soup.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (!soup[t][c].allFinite())
        throw InputError(str("STL file '", path, "': triangle ", t + 1, " corner ", c + 1,
                             " has a non-finite coordinate, expected finite numbers"));
}

}  // namespace

void write_stl(const std::string& path, const TriangleSoup& soup, const std::string& name,
               int significant_digits) {
  check_soup(path, soup, significant_digits);
  const std::string solid = solid_name(name);
  const NumberFormat format(significant_digits);
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out)
      throw InputError(str("STL file '", path, "': cannot open '", partial, "' for writing"));
    out << "solid " << solid << '\n';
    std::string line;
    for (const auto& tri : soup) {
      const Vec3 cross = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
      const double norm = cross.norm();
      const Vec3 normal = norm > 0.0 ? Vec3(cross / norm) : Vec3::Zero();
      line = "  facet normal";
      format.append(line, normal);
      line += "\n    outer loop\n";
      for (const Vec3& v : tri) {
        line += "      vertex";
        format.append(line, v);
        line += '\n';
      }
      line += "    endloop\n  endfacet\n";
      out << line;
    }
    out << "endsolid " << solid << '\n';
    out.flush();
    if (!out) {
      out.close();
      std::remove(partial.c_str());
      throw InputError(str("STL file '", path, "': write error on '", partial, "'"));
    }
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    std::remove(partial.c_str());
    throw InputError(
        str("STL file '", path, "': cannot rename '", partial, "' onto it: ", ec.message()));
  }
}

}  // namespace dem::io
