// Readers for triangle-mesh files (walls, clump surfaces): STL (ASCII and binary) and Wavefront
// OBJ. They return the raw triangle soup, in file order and winding, in the file's units; weld
// and index it with core::build_tri_mesh(soup, path).
// STL flavour: a file is binary when its size is exactly 84 + 50 n bytes, n being the count in
// bytes 80..83 (so a binary file whose header begins with "solid" is still read as binary);
// otherwise it must be ASCII ("solid ... facet ... endsolid"). Stored facet normals are ignored
// (the winding defines the normal). OBJ: only "v" and "f" lines matter; faces with more than
// three corners are fan-triangulated (0,k,k+1); negative indices count back from the last vertex
// defined; "vt", "vn", groups, materials and other lines are ignored.
// Errors: every problem is a core::InputError naming the file and where (line for ASCII and OBJ,
// byte offset and 1-based triangle for binary STL), what was found and what was expected.
// Nothing is skipped silently; a file without any triangle is an error.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace dem::io {

using TriangleSoup = std::vector<std::array<core::Vec3, 3>>;

TriangleSoup read_stl(const std::string& path);
TriangleSoup read_obj(const std::string& path);

// Dispatches on the extension, case-insensitive: .stl or .obj.
TriangleSoup read_triangle_mesh(const std::string& path);

}  // namespace dem::io
