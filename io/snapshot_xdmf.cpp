#include "io/snapshot_xdmf.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/errors.hpp"

namespace dem::io::snapshot {
namespace {

using core::str;

std::string xml_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '&' || c == '<' || c == '>' || c == '"')
      out += str("&#", static_cast<int>(c), ';');  // a numeric character reference
    else
      out += c;
  }
  return out;
}

std::string shortest_text(double value) {  // the shortest decimal that reads back as `value`
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

const char* number_type(h5::Type type) {  // XDMF NumberType and Precision
  switch (type) {
    case h5::Type::kFloat64:
      return "NumberType=\"Float\" Precision=\"8\"";
    case h5::Type::kInt64:
      return "NumberType=\"Int\" Precision=\"8\"";
    case h5::Type::kInt32:
      return "NumberType=\"Int\" Precision=\"4\"";
    case h5::Type::kUint8:
      return "NumberType=\"UChar\" Precision=\"1\"";
  }
  return "";
}

void append_data_item(std::ostringstream& out, const std::string& file, const KindLayout& kind,
                      std::size_t field, std::int64_t count) {
  const FieldLayout& f = kind.fields[field];
  out << "          <DataItem Dimensions=\"" << kind.rows(field, count);
  if (f.width > 1) out << ' ' << f.width;
  out << "\" " << number_type(f.type) << " Format=\"HDF\">" << xml_escape(file) << ":/"
      << kind.path(f) << "</DataItem>\n";
}

void append_grid(std::ostringstream& out, const KindLayout& kind, const SnapshotEntry& entry,
                 const KindContents& contents) {
  const std::string& file = entry.file;
  out << "      <Grid Name=\"step_" << entry.step << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << shortest_text(entry.time) << "\"/>\n"
      << "        <Topology TopologyType=\"" << kind.topology << "\" NumberOfElements=\""
      << contents.count << "\" NodesPerElement=\"" << kind.nodes_per_cell << "\"/>\n"
      << "        <Geometry GeometryType=\"XYZ\">\n";
  append_data_item(out, file, kind, 0, contents.count);
  out << "        </Geometry>\n";
  const char* center = kind.nodes_per_cell == 1 ? "Node" : "Cell";  // points: point data
  for (std::size_t f = 1; f < kind.fields.size(); ++f) {
    if ((contents.fields >> f & 1U) == 0) continue;
    out << "        <Attribute Name=\"" << kind.fields[f].name << "\" AttributeType=\""
        << (kind.fields[f].width == 3 ? "Vector" : "Scalar") << "\" Center=\"" << center << "\">\n";
    append_data_item(out, file, kind, f, contents.count);
    out << "        </Attribute>\n";
  }
  out << "      </Grid>\n";
}

}  // namespace

std::string xdmf_index(int kind, const std::string& name,
                       std::span<const IndexedSnapshot> snapshots) {
  const KindLayout& layout = kind_layout(kind);
  std::ostringstream out;
  out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      << "    <Grid Name=\"" << xml_escape(name)
      << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const IndexedSnapshot& snapshot : snapshots) {
    const KindContents& contents = snapshot.contents[static_cast<std::size_t>(kind)];
    if (contents.count > 0) append_grid(out, layout, snapshot.entry, contents);
  }
  out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return out.str();
}

void replace_file(const std::filesystem::path& target, const std::string& text) {
  std::filesystem::path temporary = target;
  temporary += ".tmp";
  std::ofstream file(temporary, std::ios::trunc);
  if (!file) throw std::runtime_error(str("cannot open ", temporary.string(), " for writing"));
  file << text;
  file.close();
  if (!file) throw std::runtime_error(str("writing ", temporary.string(), " failed"));
  std::filesystem::rename(temporary, target);
}

}  // namespace dem::io::snapshot
