#include "io/snapshot_file.hpp"

#include <hdf5.h>

#include <cmath>
#include <vector>

#include "core/errors.hpp"

namespace dem::io::snapshot {
namespace {

namespace fs = std::filesystem;
using core::str;
using h5::Handle;
using h5::mpi_ok;
using h5::Slab;

std::size_t field_count(const KindLayout& kind) { return kind.fields.size(); }

// The records of a kind on this rank: the length of its counting field (one value per record).
std::size_t record_count(const KindLayout& kind, const std::array<Column, kMaxFields>& columns) {
  return columns[1].size / static_cast<std::size_t>(kind.fields[1].width);
}

// Slot of the (kind, field) flags in the reduced vector of agree_on_frame.
constexpr std::size_t kHeader = 5;  // bad input, step, -step, time, -time
std::size_t flag_slot(int kind, std::size_t field) {
  return kHeader + 2 * (static_cast<std::size_t>(kind) * kMaxFields + field);
}

// The problems with one kind's spans on this rank; sets the given/missing flags of its optional
// fields (a rank with no records of the kind has no say).
std::string check_kind(int k, const SnapshotFrame& frame, std::vector<double>& flags) {
  const KindLayout& kind = kind_layout(k);
  const std::array<Column, kMaxFields> cols = columns(frame, k);
  const std::size_t n = record_count(kind, cols);
  std::string problem;
  for (std::size_t f = 0; f < field_count(kind); ++f) {
    const FieldLayout& field = kind.fields[f];
    if (field.optional && n > 0) flags[flag_slot(k, f) + (cols[f].size > 0 ? 0 : 1)] = 1.0;
    if (field.optional && cols[f].size == 0) continue;
    const std::size_t wanted = n * static_cast<std::size_t>(kind.values_per_record(f));
    if (cols[f].size != wanted)
      problem += str(" ", kind.name, ".", field.name, " has ", cols[f].size, " values for ", n,
                     " records (", kind.fields[1].name, ");");
  }
  return problem;
}

// This rank's slab of a field: the geometry has nodes_per_cell rows per record.
Slab field_slab(const KindLayout& kind, std::size_t field, const Slab& records) {
  return {kind.rows(field, records.total), kind.rows(field, records.offset),
          kind.rows(field, records.local)};
}

KindContents write_kind(MPI_Comm comm, hid_t file, hid_t transfer, int k,
                        const SnapshotFrame& frame, std::uint32_t fields) {
  const KindLayout& kind = kind_layout(k);
  const std::array<Column, kMaxFields> cols = columns(frame, k);
  const Slab records = h5::find_slab(comm, static_cast<std::int64_t>(record_count(kind, cols)));
  if (*kind.group != '\0') {
    Handle group(H5Gcreate2(file, kind.group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                 str("H5Gcreate2 ", kind.group));
    group.close(str("H5Gclose ", kind.group));
  }
  for (std::size_t f = 0; f < field_count(kind); ++f) {
    if ((fields >> f & 1U) == 0) continue;
    const FieldLayout& field = kind.fields[f];
    h5::write_slab(file, transfer, kind.path(field), field.type, field.width, cols[f].data,
                   field_slab(kind, f, records));
  }
  return {records.total, fields};
}

// Rows and width of a dataset (width 1 for a 1-D one); InputError unless it is 1-D or 2-D.
std::array<hsize_t, 2> dataset_shape(hid_t file, const std::string& path,
                                     const std::string& where) {
  Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "H5Dopen2 " + path);
  Handle space(H5Dget_space(set.get()), H5Sclose, "H5Dget_space " + path);
  const int dims =
      h5::check(H5Sget_simple_extent_ndims(space.get()), "H5Sget_simple_extent_ndims " + path);
  if (dims != 1 && dims != 2) throw core::InputError(str(where, ": /", path, " is ", dims, "-D"));
  std::array<hsize_t, 2> extent = {0, 1};
  h5::check(H5Sget_simple_extent_dims(space.get(), extent.data(), nullptr),
            "H5Sget_simple_extent_dims " + path);
  space.close("H5Sclose " + path);
  set.close("H5Dclose " + path);
  return extent;
}

KindContents probe_kind(hid_t file, int k, const std::string& where) {
  const KindLayout& kind = kind_layout(k);
  const auto has = [&](const std::string& path) {
    return h5::check(H5Lexists(file, path.c_str(), H5P_DEFAULT), "H5Lexists " + path) > 0;
  };
  if (*kind.group != '\0' && !has(kind.group)) return {};  // written before this kind existed
  KindContents contents;
  for (std::size_t f = 0; f < field_count(kind); ++f) {
    const FieldLayout& field = kind.fields[f];
    const std::string path = kind.path(field);
    if (!has(path)) {
      if (field.optional) continue;
      throw core::InputError(str(where, " has no dataset /", path));
    }
    const std::array<hsize_t, 2> shape = dataset_shape(file, path, where);
    const auto rows = static_cast<std::int64_t>(shape[0]);
    if (f == 0) {
      if (rows % kind.nodes_per_cell != 0)
        throw core::InputError(str(where, ": /", path, " has ", rows, " rows, not a multiple of ",
                                   kind.nodes_per_cell));
      contents.count = rows / kind.nodes_per_cell;
    }
    if (rows != kind.rows(f, contents.count) || shape[1] != static_cast<hsize_t>(field.width))
      throw core::InputError(str(where, ": /", path, " is ", shape[0], "x", shape[1], ", expected ",
                                 kind.rows(f, contents.count), "x", field.width));
    contents.fields |= 1U << f;
  }
  return contents;
}

}  // namespace

FieldMasks agree_on_frame(MPI_Comm comm, const SnapshotFrame& frame, long step, double time) {
  std::vector<double> flags(kHeader + 2 * kKindCount * kMaxFields, 0.0);
  std::string problem;
  for (int k = 0; k < kKindCount; ++k) problem += check_kind(k, frame, flags);
  if (step < 0 || !std::isfinite(time)) problem += str(" step ", step, ", time ", time);
  const double s = static_cast<double>(step);
  flags[0] = problem.empty() ? 0.0 : 1.0;
  flags[1] = s, flags[2] = -s, flags[3] = time, flags[4] = -time;
  mpi_ok(MPI_Allreduce(MPI_IN_PLACE, flags.data(), static_cast<int>(flags.size()), MPI_DOUBLE,
                       MPI_MAX, comm),
         "MPI_Allreduce");
  if (flags[0] > 0.0)
    throw core::InvariantError(str("SnapshotWriter::write: bad input on at least one rank",
                                   problem.empty() ? "" : "; on this rank:" + problem));
  if (flags[1] != -flags[2] || flags[3] != -flags[4])
    throw core::InvariantError(str("SnapshotWriter::write: step or time differs between ranks ",
                                   "(this rank: step ", step, ", time ", time, ")"));
  FieldMasks masks{};
  for (int k = 0; k < kKindCount; ++k) {
    const KindLayout& kind = kind_layout(k);
    for (std::size_t f = 0; f < field_count(kind); ++f) {
      const bool given = flags[flag_slot(k, f)] > 0.0, missing = flags[flag_slot(k, f) + 1] > 0.0;
      if (kind.fields[f].optional && given && missing)
        throw core::InvariantError(str("SnapshotWriter::write: ", kind.name, ".",
                                       kind.fields[f].name,
                                       " given on some ranks and not on others"));
      if (!kind.fields[f].optional || given) masks[static_cast<std::size_t>(k)] |= 1U << f;
    }
  }
  return masks;
}

FileContents write_snapshot_file(MPI_Comm comm, const fs::path& path, const SnapshotFrame& frame,
                                 const FieldMasks& fields, long step, double time) {
  h5::ParallelFile file(comm, path.string());
  FileContents contents;
  for (int k = 0; k < kKindCount; ++k)
    contents[static_cast<std::size_t>(k)] =
        write_kind(comm, file.get(), file.transfer(), k, frame, fields[static_cast<std::size_t>(k)]);
  const std::int64_t step_value = step;
  h5::write_attribute(file.get(), "step", h5::Type::kInt64, &step_value);
  h5::write_attribute(file.get(), "time", h5::Type::kFloat64, &time);

  file.close();
  return contents;
}

FileContents probe_snapshot_file(const fs::path& dir, const SnapshotEntry& entry) {
  const fs::path relative(entry.file);
  if (relative.empty() || relative.is_absolute())
    throw core::InputError(str("snapshot for step ", entry.step, ": file '", entry.file,
                               "' must be a path relative to the output folder ", dir.string()));
  const fs::path path = dir / relative;
  const std::string where = str("snapshot file ", path.string(), " (step ", entry.step, ")");
  if (!fs::is_regular_file(path)) throw core::InputError(where + " does not exist");
  if (h5::check(H5Fis_hdf5(path.c_str()), "H5Fis_hdf5 " + path.string()) == 0)
    throw core::InputError(where + " is not an HDF5 file");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
              "H5Fopen " + path.string());
  if (h5::check(H5Aexists(file.get(), "step"), "H5Aexists step") == 0)
    throw core::InputError(where + " has no step attribute");
  Handle attribute(H5Aopen(file.get(), "step", H5P_DEFAULT), H5Aclose, "H5Aopen step");
  std::int64_t step = -1;
  h5::check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &step), "H5Aread step");
  attribute.close("H5Aclose step");
  if (step != entry.step) throw core::InputError(str(where, " holds step ", step));

  FileContents contents;
  for (int k = 0; k < kKindCount; ++k)
    contents[static_cast<std::size_t>(k)] = probe_kind(file.get(), k, where);
  file.close("H5Fclose " + path.string());
  return contents;
}

}  // namespace dem::io::snapshot
