// The layout of a snapshot file, one table for every kind of record (pebbles, contacts, bonds,
// walls), shared by the file writer, the file probe and the XDMF index so that the three cannot
// disagree. A kind's first field is its geometry: nodes_per_cell rows of xyz per record (1 for the
// pebble points, 2 for the contact and bond lines, 3 for the wall triangles); its second field
// counts the records (one value per record); the rest are per-record values (XDMF point data for
// pebbles, cell data for the others). Pebble datasets sit at the file's root (the layout of the
// first version, kept); the other kinds in a group named after the kind.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "io/hdf5_util.hpp"
#include "io/snapshot_frame.hpp"

namespace dem::io::snapshot {

inline constexpr int kKindCount = kSnapshotKinds;

struct FieldLayout {
  const char* name;
  int width;  // values per row
  h5::Type type;
  bool optional;  // may be absent from a file (then every rank with records leaves it out)
};

struct KindLayout {
  const char* name;      // the kind's name: HDF5 group (not for pebbles) and XDMF index name
  const char* group;     // "" for the file's root
  const char* topology;  // XDMF TopologyType
  int nodes_per_cell;
  std::span<const FieldLayout> fields;

  std::string path(const FieldLayout& field) const;  // dataset path inside the file
  std::int64_t rows(std::size_t field, std::int64_t records) const {
    return field == 0 ? records * nodes_per_cell : records;
  }
  std::int64_t values_per_record(std::size_t field) const {
    return rows(field, 1) * fields[field].width;
  }
};

const KindLayout& kind_layout(int kind);  // kind: static_cast<int>(SnapshotKind)

using KindContents = SnapshotKindContents;
using FileContents = std::array<KindContents, kKindCount>;

// One value span of a caller's frame: data and number of values.
struct Column {
  const void* data = nullptr;
  std::size_t size = 0;
};
inline constexpr std::size_t kMaxFields = 6;
// The spans of `frame` for `kind`, in field order (entries past the kind's fields stay empty).
std::array<Column, kMaxFields> columns(const SnapshotFrame& frame, int kind);

}  // namespace dem::io::snapshot
