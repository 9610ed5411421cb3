// Triangle soups of simple shapes for the mesh tests.
#pragma once
#include <array>
#include <vector>

#include "core/types.hpp"

namespace dem::testing {

using Soup = std::vector<std::array<core::Vec3, 3>>;

// Two triangles o, o+u, o+u+v and o, o+u+v, o+v: a parallelogram with normal along u x v; its
// diagonal runs from o to o+u+v.
inline void add_quad(Soup& soup, const core::Vec3& o, const core::Vec3& u, const core::Vec3& v) {
  soup.push_back({o, o + u, o + u + v});
  soup.push_back({o, o + u + v, o + v});
}

// Axis-aligned cube [origin, origin + side]^3, 12 triangles with outward normals.
inline Soup cube_soup(const core::Vec3& origin, double side) {
  const core::Vec3 x = side * core::Vec3::UnitX(), y = side * core::Vec3::UnitY(),
                   z = side * core::Vec3::UnitZ();
  Soup soup;
  add_quad(soup, origin + z, x, y);  // top, +z
  add_quad(soup, origin, y, x);      // bottom, -z
  add_quad(soup, origin + x, y, z);  // +x
  add_quad(soup, origin, z, y);      // -x
  add_quad(soup, origin + y, z, x);  // +y
  add_quad(soup, origin, x, z);      // -y
  return soup;
}

}  // namespace dem::testing
