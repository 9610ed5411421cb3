// ASCII STL writer for triangle soups (particle surfaces, clump templates, walls): one facet per
// triangle in the given order and winding, with its unit normal (b - a) x (c - a) (zero for a
// degenerate triangle). Numbers are written by std::to_chars: by default the shortest text that
// reads back to the same double (io::read_stl returns the identical soup), or with the given
// number of significant digits (1..17) for smaller files.
// The file is written to "<path>.partial" and renamed onto path when complete, so no half-written
// mesh is ever left under path. Errors (empty soup, non-finite coordinate, digits out of range,
// file not writable) are core::InputError naming the file; on error nothing is left behind.
#pragma once
#include <string>

#include "io/mesh_reader.hpp"

namespace dem::io {

// name: the solid's name; characters that would break the "solid <name>" line (white space,
// control characters) become '_', an empty name becomes "mesh".
void write_stl(const std::string& path, const TriangleSoup& soup, const std::string& name,
               int significant_digits = 0);

}  // namespace dem::io
