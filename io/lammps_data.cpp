#include "io/lammps_data.hpp"

#include <zlib.h>

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string_view>
#include <type_traits>
#include <unordered_map>

#include "core/errors.hpp"

namespace dem::io {
namespace {

using core::InputError;
using core::str;

// Whole file as text; gzread passes plain files through unchanged, so one path serves both.
std::string read_file_text(const std::string& path) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) throw InputError(str(path, ": cannot open LAMMPS data file"));
  gzbuffer(file, 1 << 17);
  std::string text;
  std::array<char, 1 << 16> chunk;
  for (;;) {
    const int got = gzread(file, chunk.data(), static_cast<unsigned>(chunk.size()));
    int code = Z_OK;
    const std::string why = gzerror(file, &code);
    if (got < 0 || (code != Z_OK && code != Z_STREAM_END)) {  // a truncated stream ends in Z_BUF_ERROR
      gzclose(file);
      throw InputError(str(path, ": read error (", why, "); truncated or corrupt gzip file?"));
    }
    if (got == 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(got));
  }
  gzclose(file);
  return text;
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

// One line of the file: `content` before any '#', `comment` after it, both trimmed.
struct Line {
  int number = 0;
  std::string_view content;
  std::string_view comment;
  std::vector<std::string_view> tokens;
};

class LineReader {
 public:
  LineReader(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  // Next line, blank ones included; false at the end of the file.
  bool next(Line& line) {
    if (pos_ >= text_.size()) return false;
    auto end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    std::string_view raw = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    line.number = ++number_;
    const auto hash = raw.find('#');
    line.comment = hash == std::string_view::npos ? std::string_view{} : trim(raw.substr(hash + 1));
    line.content = trim(raw.substr(0, hash));
    line.tokens.clear();
    std::size_t i = 0;
    while (i < line.content.size()) {
      const auto start = line.content.find_first_not_of(" \t", i);
      if (start == std::string_view::npos) break;
      auto stop = line.content.find_first_of(" \t", start);
      if (stop == std::string_view::npos) stop = line.content.size();
      line.tokens.push_back(line.content.substr(start, stop - start));
      i = stop;
    }
    return true;
  }

  template <typename... Args>
  [[noreturn]] void fail(int line, const Args&... args) const {
    throw InputError(str(path_, ":", line, ": ", args...));
  }

  template <typename T>
  T number(const Line& line, std::size_t k, const char* what) const {
    const std::string_view t = line.tokens[k];
    T value{};
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (ec != std::errc() || ptr != t.data() + t.size())
      fail(line.number, what, ": '", t, "' is not a valid number");
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) fail(line.number, what, ": '", t, "' is not finite");
    }
    return value;
  }

 private:
  const std::string& path_;
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

bool starts_section(const Line& line) {
  return !line.content.empty() && std::isalpha(static_cast<unsigned char>(line.content[0]));
}

// The words after the leading numbers of a header line ("1 atom types" -> "atom types").
std::string header_keyword(const Line& line, std::size_t numbers) {
  std::string keyword;
  for (std::size_t k = numbers; k < line.tokens.size(); ++k) {
    if (!keyword.empty()) keyword += ' ';
    keyword += line.tokens[k];
  }
  return keyword;
}

struct Header {
  std::int64_t atoms = -1;
  int atom_types = 1;
  std::array<bool, 3> has_bounds{false, false, false};
  core::Vec3 lo = core::Vec3::Zero();
  core::Vec3 hi = core::Vec3::Zero();
};

// Reads header lines up to the first section keyword, which is left in `line`.
bool read_header(LineReader& in, Line& line, Header& header) {
  static constexpr std::array<const char*, 3> kBoundKeys{"xlo xhi", "ylo yhi", "zlo zhi"};
  in.next(line);  // title
  while (in.next(line)) {
    if (line.tokens.empty()) continue;
    if (starts_section(line)) return true;
    const std::string two = header_keyword(line, 2);
    bool bound = false;
    for (int d = 0; d < 3; ++d) {
      if (two != kBoundKeys[d]) continue;
      header.lo[d] = in.number<double>(line, 0, kBoundKeys[d]);
      header.hi[d] = in.number<double>(line, 1, kBoundKeys[d]);
      if (!(header.lo[d] < header.hi[d]))
        in.fail(line.number, "box '", two, "' needs lo < hi, got ", header.lo[d], " ", header.hi[d]);
      header.has_bounds[d] = bound = true;
    }
    if (bound) continue;
    if (header_keyword(line, 3) == "xy xz yz") {
      for (std::size_t k = 0; k < 3; ++k)
        if (in.number<double>(line, k, "tilt factor") != 0.0)
          in.fail(line.number, "triclinic boxes are not supported (non-zero tilt factor)");
      continue;
    }
    const std::string one = header_keyword(line, 1);
    const auto count = in.number<std::int64_t>(line, 0, one.c_str());
    if (count < 0) in.fail(line.number, "'", one, "' must not be negative, got ", count);
    if (one == "atoms") {
      header.atoms = count;
    } else if (one == "atom types") {
      if (count < 1) in.fail(line.number, "'atom types' must be at least 1, got ", count);
      header.atom_types = static_cast<int>(count);
    } else if (count != 0) {
      in.fail(line.number, "header '", line.content, "': only spheres are supported (atoms, atom "
              "types, box bounds); '", one, "' must be 0 or absent");
    }
  }
  return false;
}

// Data lines of one section, up to the next section keyword (left in `line`) or the end.
template <typename OnRecord>
bool read_section(LineReader& in, Line& line, OnRecord&& on_record) {
  while (in.next(line)) {
    if (line.tokens.empty()) continue;
    if (starts_section(line)) return true;
    on_record(line);
  }
  return false;
}

SphereRecord parse_atom(const LineReader& in, const Line& line, const Header& header) {
  if (line.tokens.size() != 7 && line.tokens.size() != 10)
    in.fail(line.number, "Atoms line needs 'id type diameter density x y z [ix iy iz]' (7 or 10 "
            "values, atom_style sphere), got ", line.tokens.size());
  SphereRecord s;
  s.id = in.number<std::int64_t>(line, 0, "atom id");
  s.type = in.number<int>(line, 1, "atom type");
  s.diameter = in.number<double>(line, 2, "diameter");
  s.density = in.number<double>(line, 3, "density");
  for (int d = 0; d < 3; ++d) s.x[d] = in.number<double>(line, 4 + d, "position");
  if (s.id < 1) in.fail(line.number, "atom id must be >= 1, got ", s.id);
  if (s.type < 1 || s.type > header.atom_types)
    in.fail(line.number, "atom type ", s.type, " outside 1..", header.atom_types, " (header 'atom types')");
  if (!(s.diameter > 0.0)) in.fail(line.number, "diameter must be > 0, got ", s.diameter);
  if (!(s.density > 0.0)) in.fail(line.number, "density must be > 0, got ", s.density);
  for (int d = 0; d < 3; ++d)
    if (s.x[d] < header.lo[d] || s.x[d] > header.hi[d])
      in.fail(line.number, "atom ", s.id, " lies outside the box in ", "xyz"[d], ": ", s.x[d],
              " not in [", header.lo[d], ", ", header.hi[d], "]");
  return s;
}

}  // namespace

LammpsData read_lammps_data(const std::string& path) {
  const std::string text = read_file_text(path);
  LineReader in(path, text);
  Line line;
  Header header;
  LammpsData data;
  bool more = read_header(in, line, header);
  if (header.atoms < 0) in.fail(line.number, "header has no 'N atoms' line before the first section");
  for (int d = 0; d < 3; ++d)
    if (!header.has_bounds[d])
      in.fail(line.number, "header has no '", "xyz"[d], "lo ", "xyz"[d], "hi' line");
  data.box_lo = header.lo;
  data.box_hi = header.hi;
  data.spheres.reserve(static_cast<std::size_t>(header.atoms));

  std::unordered_map<std::int64_t, std::size_t> index_of;  // id -> position in data.spheres
  std::vector<int> line_of;                                // Atoms line of each record
  int atoms_line = 0, velocities_line = 0, molecules_line = 0;
  while (more) {
    const std::string name(line.content);
    const int at = line.number;
    if (name == "Atoms") {
      if (atoms_line) in.fail(at, "second Atoms section (first at line ", atoms_line, ")");
      if (!line.comment.empty() && line.comment != "sphere" && line.comment != "granular")
        in.fail(at, "Atoms section is atom_style '", line.comment, "'; only sphere/granular is read");
      atoms_line = at;
      more = read_section(in, line, [&](const Line& l) {
        const SphereRecord s = parse_atom(in, l, header);
        const auto [it, fresh] = index_of.emplace(s.id, data.spheres.size());
        if (!fresh) in.fail(l.number, "atom id ", s.id, " repeats the one at line ", line_of[it->second]);
        data.spheres.push_back(s);
        line_of.push_back(l.number);
      });
      if (static_cast<std::int64_t>(data.spheres.size()) != header.atoms)
        in.fail(at, "Atoms section has ", data.spheres.size(), " lines, header says ", header.atoms, " atoms");
    } else if (name == "Velocities") {
      if (!atoms_line) in.fail(at, "Velocities section before the Atoms section");
      if (velocities_line) in.fail(at, "second Velocities section (first at line ", velocities_line, ")");
      velocities_line = at;
      std::vector<bool> seen(data.spheres.size(), false);
      std::int64_t count = 0;
      more = read_section(in, line, [&](const Line& l) {
        if (l.tokens.size() != 7)
          in.fail(l.number, "Velocities line needs 'id vx vy vz wx wy wz' (7 values), got ", l.tokens.size());
        const auto id = in.number<std::int64_t>(l, 0, "atom id");
        const auto it = index_of.find(id);
        if (it == index_of.end()) in.fail(l.number, "velocity for atom id ", id, ", which is not in Atoms");
        if (seen[it->second]) in.fail(l.number, "second velocity line for atom id ", id);
        seen[it->second] = true;
        ++count;
        SphereRecord& s = data.spheres[it->second];
        for (int d = 0; d < 3; ++d) s.v[d] = in.number<double>(l, 1 + d, "velocity");
        for (int d = 0; d < 3; ++d) s.omega[d] = in.number<double>(l, 4 + d, "angular velocity");
      });
      if (count != header.atoms)
        in.fail(at, "Velocities section has ", count, " lines, header says ", header.atoms, " atoms");
    } else if (name == "Molecules") {  // fix property/atom mol: "id molecule-id"
      if (!atoms_line) in.fail(at, "Molecules section before the Atoms section");
      if (molecules_line) in.fail(at, "second Molecules section (first at line ", molecules_line, ")");
      molecules_line = at;
      std::vector<bool> seen(data.spheres.size(), false);
      std::int64_t count = 0;
      more = read_section(in, line, [&](const Line& l) {
        if (l.tokens.size() != 2) in.fail(l.number, "Molecules line needs 'id molecule' (2 values), got ", l.tokens.size());
        const auto id = in.number<std::int64_t>(l, 0, "atom id");
        const auto it = index_of.find(id);
        if (it == index_of.end()) in.fail(l.number, "molecule for atom id ", id, ", which is not in Atoms");
        if (seen[it->second]) in.fail(l.number, "second molecule line for atom id ", id);
        seen[it->second] = true;
        ++count;
        const auto mol = in.number<std::int64_t>(l, 1, "molecule id");
        if (mol < 1) in.fail(l.number, "molecule id ", mol, " (must be >= 1)");
        data.spheres[it->second].molecule = mol;
      });
      if (count != header.atoms)
        in.fail(at, "Molecules section has ", count, " lines, header says ", header.atoms, " atoms");
    } else if (name == "Masses") {
      more = read_section(in, line, [](const Line&) {});
    } else {
      in.fail(at, "section '", name, "' is not supported (Atoms, Velocities, Molecules; Masses is "
              "skipped)");
    }
  }
  if (!atoms_line && header.atoms > 0)
    in.fail(line.number, "no Atoms section, header says ", header.atoms, " atoms");
  return data;
}

}  // namespace dem::io
