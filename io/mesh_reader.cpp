#include "io/mesh_reader.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>

#include "core/errors.hpp"

namespace dem::io {
namespace {

using core::InputError;
using core::str;
using core::Vec3;

constexpr std::size_t kStlHeaderBytes = 84;  // 80-byte header + uint32 triangle count
constexpr std::size_t kStlRecordBytes = 50;  // normal, 3 vertices (12 float32), uint16 attribute

std::string read_file_bytes(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(str("mesh file '", path, "': no such file, expected an existing mesh file"));
  if (!fs::is_regular_file(path, ec))
    throw InputError(str("mesh file '", path, "': not a regular file, expected a mesh file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(str("mesh file '", path, "': cannot be opened for reading"));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(str("mesh file '", path, "': read error"));
  if (bytes.empty())
    throw InputError(str("mesh file '", path, "': the file is empty, expected triangles"));
  return bytes;
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// Parses a whole token as a finite real number; false if it is not one.
bool parse_real(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  return result.ec == std::errc() && result.ptr == end && !token.empty() && std::isfinite(value);
}

std::uint32_t read_u32_le(const std::string& bytes, std::size_t offset) {
  std::uint32_t value = 0;
  for (int i = 3; i >= 0; --i)
    value = (value << 8) | static_cast<unsigned char>(bytes[offset + static_cast<std::size_t>(i)]);
  return value;
}

// ---- STL, binary ---------------------------------------------------------------------------

TriangleSoup parse_binary_stl(const std::string& path, const std::string& bytes) {
  const std::uint32_t count = read_u32_le(bytes, 80);
  if (count == 0)
    throw InputError(str("mesh file '", path,
                         "': binary STL header (byte offset 80) declares 0 triangles, expected "
                         "at least one"));
  TriangleSoup soup(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const std::size_t record = kStlHeaderBytes + kStlRecordBytes * t;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) {
        const std::size_t offset = record + 12 + 12 * static_cast<std::size_t>(c) + 4 * k;
        const float value = std::bit_cast<float>(read_u32_le(bytes, offset));
        if (!std::isfinite(value))
          throw InputError(str("mesh file '", path, "': binary STL triangle ", t + 1,
                               " (byte offset ", offset, "): vertex ", c + 1,
                               " has a non-finite coordinate, expected a finite float32"));
        soup[t][c][k] = static_cast<double>(value);
      }
  }
  return soup;
}

// note: why the file is taken for binary when its size is wrong.
[[noreturn]] void throw_bad_binary_size(const std::string& path, std::size_t size,
                                        std::uint32_t count, const std::string& note) {
  const std::uint64_t expected = kStlHeaderBytes + std::uint64_t{kStlRecordBytes} * count;
  if (size > expected)
    throw InputError(str("mesh file '", path, "': ", note, "binary STL header declares ", count,
                         " triangles (", expected, " bytes) but the file has ", size,
                         " bytes: unexpected data from byte offset ", expected));
  const std::size_t complete = (size - kStlHeaderBytes) / kStlRecordBytes;
  throw InputError(str("mesh file '", path, "': ", note,
                       "truncated binary STL: the header declares ", count, " triangles (",
                       expected, " bytes) but the file has ", size, " bytes; triangle ",
                       complete + 1, " at byte offset ",
                       kStlHeaderBytes + kStlRecordBytes * complete, " is incomplete"));
}

// ---- STL, ASCII ----------------------------------------------------------------------------

struct Token {
  std::string_view text;
  int line = 0;
};

class TokenStream {
 public:
  TokenStream(const std::string& path, const std::string& text) : path_(path) {
    int line = 1;
    std::size_t i = 0;
    while (i < text.size()) {
      if (text[i] == '\n') ++line;
      if (std::isspace(static_cast<unsigned char>(text[i]))) {
        ++i;
        continue;
      }
      const std::size_t start = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      tokens_.push_back({std::string_view(text).substr(start, i - start), line});
    }
    last_line_ = line;
  }

  bool at_end() const { return next_ >= tokens_.size(); }
  const Token& peek() const { return tokens_[next_]; }

  const Token& next(std::string_view expected) {
    if (at_end())
      throw InputError(str(path_, ":", last_line_, ": the file ends here, expected ", expected,
                           " (truncated file?)"));
    return tokens_[next_++];
  }

  void expect(std::string_view keyword) {
    const Token& token = next(str("'", keyword, "'"));
    if (!equals_ignoring_case(token.text, keyword))
      throw InputError(
          str(path_, ":", token.line, ": found '", token.text, "', expected '", keyword, "'"));
  }

  Vec3 read_vec3(std::string_view what) {
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
      const Token& token = next(str("a number (", what, ")"));
      if (!parse_real(token.text, v[k]))
        throw InputError(str(path_, ":", token.line, ": bad number '", token.text, "' in ", what,
                             ", expected a finite real number"));
    }
    return v;
  }

  void skip_rest_of_line(int line) {
    while (!at_end() && peek().line == line) ++next_;
  }

 private:
  std::string path_;
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
  int last_line_ = 1;
};

void read_ascii_facet(TokenStream& tokens, const std::string& path, int facet_line,
                      TriangleSoup& soup) {
  tokens.expect("normal");
  tokens.read_vec3("facet normal");
  tokens.expect("outer");
  tokens.expect("loop");
  std::vector<Vec3> corners;
  while (!tokens.at_end() && equals_ignoring_case(tokens.peek().text, "vertex")) {
    tokens.next("'vertex'");
    corners.push_back(tokens.read_vec3("vertex"));
  }
  if (corners.size() != 3) {
    const int line = tokens.at_end() ? facet_line : tokens.peek().line;
    throw InputError(str(path, ":", line, ": the facet starting at line ", facet_line, " has ",
                         corners.size(), " vertices, expected 3"));
  }
  tokens.expect("endloop");
  tokens.expect("endfacet");
  soup.push_back({corners[0], corners[1], corners[2]});
}

TriangleSoup parse_ascii_stl(const std::string& path, const std::string& text) {
  TokenStream tokens(path, text);
  TriangleSoup soup;
  while (!tokens.at_end()) {
    const int solid_line = tokens.peek().line;
    tokens.expect("solid");
    tokens.skip_rest_of_line(solid_line);  // optional solid name
    for (;;) {
      const Token& token = tokens.next("'facet' or 'endsolid'");
      if (equals_ignoring_case(token.text, "endsolid")) {
        tokens.skip_rest_of_line(token.line);
        break;
      }
      if (!equals_ignoring_case(token.text, "facet"))
        throw InputError(str(path, ":", token.line, ": found '", token.text,
                             "', expected 'facet' or 'endsolid'"));
      read_ascii_facet(tokens, path, token.line, soup);
    }
  }
  if (soup.empty())
    throw InputError(str("mesh file '", path,
                         "': ASCII STL without any facet, expected at least "
                         "one triangle"));
  return soup;
}

bool begins_with_solid(const std::string& bytes) {
  const std::size_t start = bytes.find_first_not_of(" \t\r\n");
  return start != std::string::npos && bytes.size() - start >= 5 &&
         equals_ignoring_case(std::string_view(bytes).substr(start, 5), "solid");
}

// Offset of the first control byte that no text file holds, or npos.
std::size_t first_binary_byte(const std::string& bytes) {
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if ((c < 0x20 && !std::isspace(c)) || c == 0x7f) return i;
  }
  return std::string::npos;
}

// ---- OBJ -----------------------------------------------------------------------------------

struct ObjFace {
  int line;
  std::vector<long> corners;  // zero-based; negative ones already resolved
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

ObjFace parse_obj_face(const std::string& path, int line_number,
                       const std::vector<std::string_view>& words, long n_vertices) {
  if (words.size() < 4)
    throw InputError(str(path, ":", line_number, ": face has ", words.size() - 1,
                         " vertices, expected at least 3"));
  ObjFace face{line_number, {}};
  for (std::size_t w = 1; w < words.size(); ++w) {
    const std::string_view index_text = words[w].substr(0, words[w].find('/'));
    long index = 0;
    const char* end = index_text.data() + index_text.size();
    const auto result = std::from_chars(index_text.data(), end, index);
    if (result.ec != std::errc() || result.ptr != end || index == 0)
      throw InputError(str(path, ":", line_number, ": bad vertex index '", words[w],
                           "' in face, expected a nonzero integer (1-based, or negative)"));
    if (index < 0 && n_vertices + index < 0)
      throw InputError(str(path, ":", line_number, ": vertex index ", index, " out of range: only ",
                           n_vertices, " vertices are defined before this line"));
    face.corners.push_back(index < 0 ? n_vertices + index : index - 1);
  }
  return face;
}

Vec3 parse_obj_vertex(const std::string& path, int line_number,
                      const std::vector<std::string_view>& words) {
  if (words.size() < 4)
    throw InputError(
        str(path, ":", line_number, ": vertex has ", words.size() - 1, " coordinates, expected 3"));
  Vec3 v;
  for (int k = 0; k < 3; ++k)
    if (!parse_real(words[1 + k], v[k]))
      throw InputError(str(path, ":", line_number, ": bad number '", words[1 + k],
                           "' in vertex, expected a finite real number"));
  return v;
}

}  // namespace

TriangleSoup read_stl(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  const bool solid = begins_with_solid(bytes);
  if (bytes.size() >= kStlHeaderBytes) {
    const std::uint32_t count = read_u32_le(bytes, 80);
    if (bytes.size() == kStlHeaderBytes + std::uint64_t{kStlRecordBytes} * count)
      return parse_binary_stl(path, bytes);
    if (!solid) throw_bad_binary_size(path, bytes.size(), count, "");
  }
  if (!solid)
    throw InputError(str("mesh file '", path, "': ", bytes.size(),
                         " bytes: too short for a binary STL (84-byte header) and not an ASCII "
                         "STL (does not begin with 'solid')"));
  const std::size_t binary_at = first_binary_byte(bytes);
  if (binary_at != std::string::npos) {
    const std::string note =
        str("begins with 'solid' but is not ASCII (binary byte at byte offset ", binary_at, "); ");
    if (bytes.size() >= kStlHeaderBytes)
      throw_bad_binary_size(path, bytes.size(), read_u32_le(bytes, 80), note);
    throw InputError(str("mesh file '", path, "': ", note, "and its ", bytes.size(),
                         " bytes are too few for a binary STL (84-byte header)"));
  }
  return parse_ascii_stl(path, bytes);
}

TriangleSoup read_obj(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  std::vector<Vec3> vertices;
  std::vector<ObjFace> faces;
  int line_number = 0;
  std::size_t start = 0;
  while (start < bytes.size()) {
    std::size_t end = bytes.find('\n', start);
    if (end == std::string::npos) end = bytes.size();
    std::string_view line = std::string_view(bytes).substr(start, end - start);
    start = end + 1;
    ++line_number;
    line = line.substr(0, line.find('#'));
    const std::vector<std::string_view> words = split_words(line);
    if (words.empty()) continue;
    if (words[0] == "v")
      vertices.push_back(parse_obj_vertex(path, line_number, words));
    else if (words[0] == "f")
      faces.push_back(parse_obj_face(path, line_number, words, static_cast<long>(vertices.size())));
  }
  if (faces.empty())
    throw InputError(str("mesh file '", path, "': no faces ('f' lines), expected at least one"));
  TriangleSoup soup;
  const long n_vertices = static_cast<long>(vertices.size());
  for (const ObjFace& face : faces) {
    for (long index : face.corners)
      if (index >= n_vertices)
        throw InputError(str(path, ":", face.line, ": vertex index ", index + 1,
                             " out of range: the file defines ", n_vertices, " vertices"));
    for (std::size_t k = 1; k + 1 < face.corners.size(); ++k)
      soup.push_back(
          {vertices[face.corners[0]], vertices[face.corners[k]], vertices[face.corners[k + 1]]});
  }
  return soup;
}

TriangleSoup read_triangle_mesh(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".stl") return read_stl(path);
  if (extension == ".obj") return read_obj(path);
  throw InputError(str("mesh file '", path, "': unsupported extension '", extension,
                       "', expected .stl or .obj"));
}

}  // namespace dem::io
