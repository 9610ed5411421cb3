#include "io/snapshot_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/errors.hpp"
#include "io/hdf5_util.hpp"

namespace dem::io {
namespace {

namespace fs = std::filesystem;
using core::str;
using h5::Handle;
using h5::mpi_ok;
using h5::run_on_root;
using h5::Slab;

// The per-pebble fields in file order: position is the XDMF geometry, the others its attributes.
struct Field {
  const char* name;
  int width;    // values per pebble
  bool is_gid;  // int64; the other fields are float64
};
constexpr std::array<Field, 6> kFields = {{{"position", 3, false},
                                           {"radius", 1, false},
                                           {"velocity", 3, false},
                                           {"angular_velocity", 3, false},
                                           {"body_gid", 1, true},
                                           {"rotation_angle", 1, false}}};
constexpr std::size_t kAngleField = 5;  // optional

const void* field_data(const PebbleSnapshot& s, std::size_t field) {
  const std::array<const void*, 6> data = {s.position.data(), s.radius.data(),
                                           s.velocity.data(), s.angular_velocity.data(),
                                           s.body_gid.data(), s.rotation_angle.data()};
  return data[field];
}

void write_snapshot_file(MPI_Comm comm, const fs::path& path, const PebbleSnapshot& snapshot,
                         const Slab& slab, long step, double time, bool with_rotation_angle) {
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate (file access)");
  h5::check(H5Pset_fapl_mpio(access.get(), comm, MPI_INFO_NULL), "H5Pset_fapl_mpio");
  h5::check(H5Pset_coll_metadata_write(access.get(), true), "H5Pset_coll_metadata_write");
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get()), H5Fclose,
                str("H5Fcreate ", path.string()));
  Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "H5Pcreate (transfer)");
  h5::check(H5Pset_dxpl_mpio(transfer.get(), H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio");

  for (std::size_t i = 0; i < kFields.size(); ++i) {
    if (i != kAngleField || with_rotation_angle)
      h5::write_slab(file.get(), transfer.get(), kFields[i].name,
                     kFields[i].is_gid ? h5::Type::kInt64 : h5::Type::kFloat64, kFields[i].width,
                     field_data(snapshot, i), slab);
  }
  const std::int64_t step_value = step;
  h5::write_attribute(file.get(), "step", h5::Type::kInt64, &step_value);
  h5::write_attribute(file.get(), "time", h5::Type::kFloat64, &time);

  transfer.close("H5Pclose (transfer)");
  file.close(str("H5Fclose ", path.string()));
  access.close("H5Pclose (file access)");
}

// Collective check of the caller's spans, step and time; returns whether angles are written.
bool agree_on_input(MPI_Comm comm, const PebbleSnapshot& snapshot, long step, double time) {
  const std::size_t n = snapshot.radius.size();
  const bool has_angle = !snapshot.rotation_angle.empty();
  std::string problem;
  const auto expect = [&](const char* name, std::size_t size, std::size_t wanted) {
    if (size != wanted) problem += str(" ", name, " has ", size, " values for ", n, " radii;");
  };
  expect("body_gid", snapshot.body_gid.size(), n);
  expect("position", snapshot.position.size(), 3 * n);
  expect("velocity", snapshot.velocity.size(), 3 * n);
  expect("angular_velocity", snapshot.angular_velocity.size(), 3 * n);
  if (has_angle) expect("rotation_angle", snapshot.rotation_angle.size(), n);
  if (step < 0 || !std::isfinite(time)) problem += str(" step ", step, ", time ", time);

  const double bad = problem.empty() ? 0.0 : 1.0, s = static_cast<double>(step);
  const double with = n > 0 && has_angle ? 1.0 : 0.0, without = n > 0 && !has_angle ? 1.0 : 0.0;
  std::array<double, 7> flags = {bad, with, without, s, -s, time, -time};
  mpi_ok(MPI_Allreduce(MPI_IN_PLACE, flags.data(), 7, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce");
  if (flags[0] > 0.0)
    throw core::InvariantError(str("SnapshotWriter::write: bad input on at least one rank",
                                   problem.empty() ? "" : "; on this rank:" + problem));
  if (flags[1] > 0.0 && flags[2] > 0.0)
    throw core::InvariantError(
        "SnapshotWriter::write: rotation_angle given on some ranks and not on others");
  if (flags[3] != -flags[4] || flags[5] != -flags[6])
    throw core::InvariantError(str("SnapshotWriter::write: step or time differs between ranks ",
                                   "(this rank: step ", step, ", time ", time, ")"));
  return flags[1] > 0.0;
}

// Rank 0 only: checks that an adopted snapshot file is usable and reads what the index needs.
std::pair<std::int64_t, bool> probe_snapshot(const fs::path& dir, const SnapshotEntry& entry) {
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
  const auto has = [&](const char* name) {
    return h5::check(H5Lexists(file.get(), name, H5P_DEFAULT), str("H5Lexists ", name)) > 0;
  };
  for (const char* name : {"position", "radius", "velocity", "angular_velocity", "body_gid"})
    if (!has(name)) throw core::InputError(str(where, " has no dataset /", name));
  if (h5::check(H5Aexists(file.get(), "step"), "H5Aexists step") == 0)
    throw core::InputError(where + " has no step attribute");
  Handle attribute(H5Aopen(file.get(), "step", H5P_DEFAULT), H5Aclose, "H5Aopen step");
  std::int64_t step = -1;
  h5::check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &step), "H5Aread step");
  attribute.close("H5Aclose step");
  if (step != entry.step) throw core::InputError(str(where, " holds step ", step));

  Handle position(H5Dopen2(file.get(), "position", H5P_DEFAULT), H5Dclose, "H5Dopen2 position");
  Handle space(H5Dget_space(position.get()), H5Sclose, "H5Dget_space position");
  std::array<hsize_t, 2> extent = {0, 0};
  if (h5::check(H5Sget_simple_extent_ndims(space.get()), "H5Sget_simple_extent_ndims") != 2)
    throw core::InputError(where + ": /position is not N×3");
  h5::check(H5Sget_simple_extent_dims(space.get(), extent.data(), nullptr),
           "H5Sget_simple_extent_dims position");
  if (extent[1] != 3) throw core::InputError(where + ": /position is not N×3");
  const bool has_angle = has("rotation_angle");
  space.close("H5Sclose position");
  position.close("H5Dclose position");
  file.close("H5Fclose " + path.string());
  return {static_cast<std::int64_t>(extent[0]), has_angle};
}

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

void append_data_item(std::ostringstream& out, const std::string& file, const Field& field,
                      std::int64_t count) {
  out << "          <DataItem Dimensions=\"" << count;
  if (field.width > 1) out << ' ' << field.width;
  out << "\" NumberType=\"" << (field.is_gid ? "Int" : "Float")
      << "\" Precision=\"8\" Format=\"HDF\">" << xml_escape(file) << ":/" << field.name
      << "</DataItem>\n";
}

}  // namespace

SnapshotWriter::SnapshotWriter(MPI_Comm comm, std::filesystem::path out_dir, std::string basename)
    : comm_(comm), out_dir_(std::move(out_dir)), basename_(std::move(basename)) {
  if (basename_.empty() || basename_ == "." || basename_ == ".." ||
      basename_.find('/') != std::string::npos)
    throw core::InputError(
        str("snapshot basename '", basename_, "' must be a non-empty file name without '/'"));
  mpi_ok(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  run_on_root(comm_, rank_, [this] { fs::create_directories(out_dir_); });
}

std::string SnapshotWriter::file_name(long step) const {
  std::ostringstream name;
  name << basename_ << '_' << std::setw(9) << std::setfill('0') << step << ".h5";
  return name.str();
}

void SnapshotWriter::insert_grid(std::vector<Grid>& grids, Grid grid) {
  const auto at = std::lower_bound(grids.begin(), grids.end(), grid.entry.step,
                                   [](const Grid& g, long step) { return g.entry.step < step; });
  if (at != grids.end() && at->entry.step == grid.entry.step)
    *at = std::move(grid);
  else
    grids.insert(at, std::move(grid));
}

void SnapshotWriter::write(const PebbleSnapshot& snapshot, long step, double time) {
  const bool with_angle = agree_on_input(comm_, snapshot, step, time);
  const Slab slab = h5::find_slab(comm_, static_cast<std::int64_t>(snapshot.radius.size()));
  const std::string name = file_name(step);
  const fs::path final_path = out_dir_ / name;
  const fs::path partial_path = out_dir_ / (name + ".partial");
  write_snapshot_file(comm_, partial_path, snapshot, slab, step, time, with_angle);
  mpi_ok(MPI_Barrier(comm_), "MPI_Barrier");  // every rank has closed the file

  std::vector<Grid> grids = grids_;
  insert_grid(grids, Grid{SnapshotEntry{step, time, name}, slab.total, with_angle});
  run_on_root(comm_, rank_, [&] {
    fs::rename(partial_path, final_path);
    write_xdmf(grids);
  });
  grids_ = std::move(grids);
}

void SnapshotWriter::adopt_existing(const std::vector<SnapshotEntry>& entries) {
  std::vector<std::int64_t> shapes(2 * entries.size(), 0);  // count, has rotation angle
  run_on_root(comm_, rank_, [&] {
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const auto [count, has_angle] = probe_snapshot(out_dir_, entries[i]);
      shapes[2 * i] = count;
      shapes[2 * i + 1] = has_angle ? 1 : 0;
    }
  });
  mpi_ok(MPI_Bcast(shapes.data(), static_cast<int>(shapes.size()), MPI_INT64_T, 0, comm_),
         "MPI_Bcast (adopted snapshots)");
  for (std::size_t i = 0; i < entries.size(); ++i)
    insert_grid(grids_, Grid{entries[i], shapes[2 * i], shapes[2 * i + 1] != 0});
}

void SnapshotWriter::write_xdmf(const std::vector<Grid>& grids) const {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      << "    <Grid Name=\"" << xml_escape(basename_)
      << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Grid& grid : grids) {
    if (grid.count == 0) continue;  // ParaView 5.11's XDMF reader fails on an empty geometry
    const std::string& file = grid.entry.file;
    out << "      <Grid Name=\"step_" << grid.entry.step << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << shortest_text(grid.entry.time) << "\"/>\n"
        << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << grid.count
        << "\" NodesPerElement=\"1\"/>\n"
        << "        <Geometry GeometryType=\"XYZ\">\n";
    append_data_item(out, file, kFields[0], grid.count);
    out << "        </Geometry>\n";
    for (std::size_t i = 1; i < kFields.size(); ++i) {
      if (i == kAngleField && !grid.has_rotation_angle) continue;
      out << "        <Attribute Name=\"" << kFields[i].name << "\" AttributeType=\""
          << (kFields[i].width == 3 ? "Vector" : "Scalar") << "\" Center=\"Node\">\n";
      append_data_item(out, file, kFields[i], grid.count);
      out << "        </Attribute>\n";
    }
    out << "      </Grid>\n";
  }
  out << "    </Grid>\n  </Domain>\n</Xdmf>\n";

  const fs::path target = xdmf_path();
  const fs::path temporary = out_dir_ / (basename_ + ".xdmf.tmp");
  std::ofstream file(temporary, std::ios::trunc);
  if (!file) throw std::runtime_error(str("cannot open ", temporary.string(), " for writing"));
  file << out.str();
  file.close();
  if (!file) throw std::runtime_error(str("writing ", temporary.string(), " failed"));
  fs::rename(temporary, target);
}

}  // namespace dem::io
