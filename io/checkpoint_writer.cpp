// write_checkpoint and latest_checkpoint (io/checkpoint.hpp).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "io/checkpoint.hpp"
#include "io/checkpoint_records.hpp"
#include "io/hdf5_util.hpp"
#include "parallel/body_record.hpp"
#include "parallel/record_exchange.hpp"

#ifndef DEM_CODE_VERSION
#define DEM_CODE_VERSION "unknown"
#endif

namespace dem::io {

namespace fs = std::filesystem;
using core::str;
using h5::Handle;
using h5::Slab;
using h5::Type;

namespace {

constexpr const char* kPrefix = "checkpoint_";

std::string checkpoint_name(std::int64_t step) {
  std::ostringstream name;
  name << kPrefix << std::setw(12) << std::setfill('0') << step << ".h5";
  return name.str();
}

std::string joined_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (std::size_t k = 0; k < lines.size(); ++k) text += (k ? "\n" : "") + lines[k];
  return text;
}

// Sorts records by `less` through an index (records may be a few hundred bytes each).
template <typename R, typename Less>
std::vector<R> sorted(std::vector<R> records, Less less) {
  if (std::is_sorted(records.begin(), records.end(), less)) return records;
  std::vector<std::uint32_t> order(records.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return less(records[a], records[b]); });
  // Apply the permutation in place, cycle by cycle (no second array of records).
  for (std::size_t start = 0; start < order.size(); ++start) {
    if (order[start] == start) continue;
    R held = records[start];
    std::size_t at = start;
    for (std::size_t from = order[at]; from != start; from = order[at]) {
      records[at] = records[from];
      order[at] = static_cast<std::uint32_t>(at);
      at = from;
    }
    records[at] = held;
    order[at] = static_cast<std::uint32_t>(at);
  }
  return records;
}

// Sends each record to the rank that writes its range of global ids (rank r: gids in
// [r (g+1) / P, (r+1) (g+1) / P) for the largest gid g), then sorts them there by `less`. One
// send array in destination order and the result array are all the memory it takes (fresh
// pages cost more than the copies); records travel as a contiguous MPI type of their size.
template <typename R, typename GidOf, typename Less>
std::vector<R> route_to_writer(MPI_Comm comm, std::vector<R> records, std::int64_t gid_max,
                               GidOf gid_of, Less less) {
  int size = 1;
  h5::mpi_ok(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  if (size == 1) return sorted(std::move(records), less);
  const auto span = static_cast<__int128>(gid_max) + 1;
  std::vector<int> dest(records.size());
  std::vector<int> send_count(size, 0), recv_count(size, 0), send_at(size, 0), recv_at(size, 0);
  for (std::size_t i = 0; i < records.size(); ++i) {
    dest[i] = static_cast<int>(static_cast<__int128>(gid_of(records[i])) * size / span);
    ++send_count[dest[i]];
  }
  h5::mpi_ok(MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, comm),
             "MPI_Alltoall (checkpoint record counts)");
  std::int64_t received = 0;
  for (int r = 0; r < size; ++r) {
    if (r > 0) send_at[r] = send_at[r - 1] + send_count[r - 1];
    recv_at[r] = static_cast<int>(received);
    received += recv_count[r];
  }
  DEM_CHECK(received <= INT32_MAX, "checkpoint: more than 2^31 records for one rank");
  std::vector<R> send(records.size());
  std::vector<int> next = send_at;
  for (std::size_t i = 0; i < records.size(); ++i) send[next[dest[i]]++] = records[i];
  records = {};
  dest = {};
  MPI_Datatype type = MPI_DATATYPE_NULL;
  h5::mpi_ok(MPI_Type_contiguous(static_cast<int>(sizeof(R)), MPI_BYTE, &type),
             "MPI_Type_contiguous");
  h5::mpi_ok(MPI_Type_commit(&type), "MPI_Type_commit");
  std::vector<R> mine(static_cast<std::size_t>(received));
  const int rc = MPI_Alltoallv(send.data(), send_count.data(), send_at.data(), type, mine.data(),
                               recv_count.data(), recv_at.data(), type, comm);
  MPI_Type_free(&type);
  h5::mpi_ok(rc, "MPI_Alltoallv (checkpoint records)");
  send = {};
  return sorted(std::move(mine), less);
}

// Gathers records on rank 0 (replicated logs written once).
template <typename R>
std::vector<R> gather_on_root(MPI_Comm comm, const std::vector<R>& records) {
  int size = 1;
  h5::mpi_ok(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  std::vector<std::vector<R>> out(size);
  out[0] = records;
  std::int64_t bytes = 0, messages = 0;
  return par::exchange(comm, MPI_COMM_NULL, {}, out, nullptr, &bytes, &messages);
}

// Writes one column of a record set: width values per record taken by get(record, out).
class GroupWriter {
 public:
  GroupWriter(MPI_Comm comm, hid_t file, hid_t transfer, const std::string& name,
              std::int64_t local, std::vector<double>& scratch)
      : group_(H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "H5Gcreate2 " + name),
        transfer_(transfer),
        name_(name),
        slab_(h5::find_slab(comm, local)),
        scratch_(scratch) {}

  // The column goes through one buffer reused by every column of the file: fresh large
  // allocations cost a page fault per 4 KiB, more than the write itself.
  template <typename T, typename R, typename Get>
  void column(const char* name, Type type, int width, const std::vector<R>& records, Get get) {
    const std::size_t bytes = records.size() * width * sizeof(T);
    if (scratch_.size() * sizeof(double) < bytes) scratch_.resize(bytes / sizeof(double) + 1);
    T* values = reinterpret_cast<T*>(scratch_.data());
    for (std::size_t i = 0; i < records.size(); ++i) get(records[i], values + i * width);
    h5::write_slab(group_.get(), transfer_, name, type, width, values, slab_);
  }
  hid_t get() const { return group_.get(); }
  void close() { group_.close("H5Gclose " + name_); }

 private:
  Handle group_;
  hid_t transfer_;
  std::string name_;
  Slab slab_;
  std::vector<double>& scratch_;
};

void copy3(double* out, const double* in) { std::copy(in, in + 3, out); }

void write_bodies(MPI_Comm comm, hid_t file, hid_t xfer, const std::vector<par::BodyRecord>& rs,
                  std::vector<double>& scratch) {
  using R = par::BodyRecord;
  GroupWriter g(comm, file, xfer, "bodies", static_cast<std::int64_t>(rs.size()), scratch);
  g.column<std::int64_t>("gid", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.gid; });
  g.column<double>("x", Type::kFloat64, 3, rs, [](const R& r, double* o) { copy3(o, r.x); });
  g.column<double>("q", Type::kFloat64, 4, rs,
                   [](const R& r, double* o) { std::copy(r.q, r.q + 4, o); });
  g.column<double>("v", Type::kFloat64, 3, rs, [](const R& r, double* o) { copy3(o, r.v); });
  g.column<double>("w", Type::kFloat64, 3, rs, [](const R& r, double* o) { copy3(o, r.w); });
  g.column<double>("angmom", Type::kFloat64, 3, rs,
                   [](const R& r, double* o) { copy3(o, r.angmom); });
  g.column<double>("inertia", Type::kFloat64, 3, rs,
                   [](const R& r, double* o) { copy3(o, r.inertia); });
  g.column<double>("f_applied", Type::kFloat64, 3, rs,
                   [](const R& r, double* o) { copy3(o, r.f_applied); });
  g.column<double>("t_applied", Type::kFloat64, 3, rs,
                   [](const R& r, double* o) { copy3(o, r.t_applied); });
  g.column<double>("mass", Type::kFloat64, 1, rs, [](const R& r, double* o) { *o = r.mass; });
  g.column<double>("scale", Type::kFloat64, 1, rs, [](const R& r, double* o) { *o = r.scale; });
  g.column<std::int32_t>("template", Type::kInt32, 1, rs,
                         [](const R& r, std::int32_t* o) { *o = r.tmpl; });
  g.column<std::int32_t>("material", Type::kInt32, 1, rs,
                         [](const R& r, std::int32_t* o) { *o = r.material; });
  g.column<std::uint8_t>("dof", Type::kUint8, 1, rs,
                         [](const R& r, std::uint8_t* o) { *o = r.dof; });
  g.close();
}

void write_pebble_reference(MPI_Comm comm, hid_t file, hid_t xfer,
                            const std::vector<PebbleReferenceRecord>& rs,
                            std::vector<double>& scratch) {
  using R = PebbleReferenceRecord;
  GroupWriter g(comm, file, xfer, "pebble_reference", static_cast<std::int64_t>(rs.size()),
                scratch);
  g.column<std::int64_t>("key", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.key; });
  g.column<double>("x", Type::kFloat64, 3, rs, [](const R& r, double* o) { copy3(o, r.x); });
  g.close();
}

void write_contacts(MPI_Comm comm, hid_t file, hid_t xfer, const std::vector<ContactRecord>& rs,
                    std::vector<double>& scratch) {
  using R = ContactRecord;
  GroupWriter g(comm, file, xfer, "contacts", static_cast<std::int64_t>(rs.size()), scratch);
  g.column<std::int64_t>("key1", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.key1; });
  g.column<std::int64_t>("key2", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.key2; });
  g.column<double>("fs", Type::kFloat64, 3, rs, [](const R& r, double* o) { copy3(o, r.fs); });
  g.column<double>("fn", Type::kFloat64, 1, rs, [](const R& r, double* o) { *o = r.fn; });
  g.column<std::uint8_t>("flags", Type::kUint8, 1, rs,
                         [](const R& r, std::uint8_t* o) { *o = r.flags; });
  g.close();
}

void write_wall_contacts(MPI_Comm comm, hid_t file, hid_t xfer,
                         const std::vector<WallContactRecord>& rs, std::vector<double>& scratch) {
  using R = WallContactRecord;
  constexpr int kT = core::kMaxWallTouches;
  GroupWriter g(comm, file, xfer, "wall_contacts", static_cast<std::int64_t>(rs.size()), scratch);
  g.column<std::int64_t>("pebble_key", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.pebble_key; });
  g.column<std::int32_t>("wall", Type::kInt32, 1, rs,
                         [](const R& r, std::int32_t* o) { *o = r.wall; });
  g.column<std::uint8_t>("n_touch", Type::kUint8, 1, rs,
                         [](const R& r, std::uint8_t* o) { *o = r.n_touch; });
  g.column<double>("fs", Type::kFloat64, 3 * kT, rs,
                   [](const R& r, double* o) { std::copy(&r.fs[0][0], &r.fs[0][0] + 3 * kT, o); });
  g.column<double>("fn", Type::kFloat64, kT, rs,
                   [](const R& r, double* o) { std::copy(r.fn, r.fn + kT, o); });
  g.column<double>("normal", Type::kFloat64, 3 * kT, rs, [](const R& r, double* o) {
    std::copy(&r.normal[0][0], &r.normal[0][0] + 3 * kT, o);
  });
  g.column<std::uint8_t>("flags", Type::kUint8, kT, rs,
                         [](const R& r, std::uint8_t* o) { std::copy(r.flags, r.flags + kT, o); });
  g.close();
}

void write_bonds(MPI_Comm comm, hid_t file, hid_t xfer, const std::vector<BondRecord>& rs,
                 std::vector<double>& scratch) {
  using R = BondRecord;
  GroupWriter g(comm, file, xfer, "bonds", static_cast<std::int64_t>(rs.size()), scratch);
  g.column<std::int64_t>("key1", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.key1; });
  g.column<std::int64_t>("key2", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.key2; });
  g.column<std::int32_t>("model", Type::kInt32, 1, rs,
                         [](const R& r, std::int32_t* o) { *o = r.model; });
  g.column<std::uint8_t>("state", Type::kUint8, 1, rs,
                         [](const R& r, std::uint8_t* o) { *o = r.state; });
  g.column<double>("fs", Type::kFloat64, 3, rs, [](const R& r, double* o) { copy3(o, r.fs); });
  g.column<double>("mb", Type::kFloat64, 3, rs, [](const R& r, double* o) { copy3(o, r.mb); });
  g.column<double>("normal", Type::kFloat64, 3, rs,
                   [](const R& r, double* o) { copy3(o, r.normal); });
  g.column<double>("fn", Type::kFloat64, 1, rs, [](const R& r, double* o) { *o = r.fn; });
  g.column<double>("mt", Type::kFloat64, 1, rs, [](const R& r, double* o) { *o = r.mt; });
  g.close();
}

void write_bond_breaks(MPI_Comm comm, hid_t file, hid_t xfer,
                       const std::vector<BondBreakRecord>& rs, std::vector<double>& scratch) {
  using R = BondBreakRecord;
  GroupWriter g(comm, file, xfer, "bond_breaks", static_cast<std::int64_t>(rs.size()), scratch);
  g.column<double>("time", Type::kFloat64, 1, rs, [](const R& r, double* o) { *o = r.time; });
  g.column<std::int64_t>("key1", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.key1; });
  g.column<std::int64_t>("key2", Type::kInt64, 1, rs,
                         [](const R& r, std::int64_t* o) { *o = r.key2; });
  g.column<std::uint8_t>("mode", Type::kUint8, 1, rs,
                         [](const R& r, std::uint8_t* o) { *o = r.mode; });
  g.column<double>("sigma", Type::kFloat64, 1, rs, [](const R& r, double* o) { *o = r.sigma; });
  g.column<double>("tau", Type::kFloat64, 1, rs, [](const R& r, double* o) { *o = r.tau; });
  g.column<double>("point", Type::kFloat64, 3, rs,
                   [](const R& r, double* o) { copy3(o, r.point); });
  g.close();
}

// Replicated values: rank 0 writes them, the others take part with empty selections.
template <typename T>
void write_replicated(MPI_Comm comm, int rank, hid_t group, hid_t xfer, const char* name, Type type,
                      int width, const std::vector<T>& values) {
  const std::int64_t rows = static_cast<std::int64_t>(values.size()) / width;
  const Slab slab = h5::find_slab(comm, rank == 0 ? rows : 0);
  h5::write_slab(group, xfer, name, type, width, rank == 0 ? values.data() : nullptr, slab);
}

void write_templates(MPI_Comm comm, int rank, hid_t file, hid_t xfer, const core::State& s) {
  Handle g(H5Gcreate2(file, "templates", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
           "H5Gcreate2 templates");
  std::vector<std::string> names;
  std::vector<std::int64_t> first{0};
  std::vector<double> pos, radius, volume, inertia, bounding;
  for (const core::ClumpTemplate& t : s.templates) {
    names.push_back(t.name);
    for (int k = 0; k < t.size(); ++k) {
      for (int c = 0; c < 3; ++c) pos.push_back(t.pebble_pos[k][c]);
      radius.push_back(t.pebble_radius[k]);
    }
    first.push_back(first.back() + t.size());
    volume.push_back(t.volume);
    for (int c = 0; c < 3; ++c) inertia.push_back(t.inertia[c]);
    bounding.push_back(t.bounding_radius);
  }
  h5::write_string_attribute(g.get(), "names", joined_lines(names));
  write_replicated(comm, rank, g.get(), xfer, "pebble_first", Type::kInt64, 1, first);
  write_replicated(comm, rank, g.get(), xfer, "pebble_pos", Type::kFloat64, 3, pos);
  write_replicated(comm, rank, g.get(), xfer, "pebble_radius", Type::kFloat64, 1, radius);
  write_replicated(comm, rank, g.get(), xfer, "volume", Type::kFloat64, 1, volume);
  write_replicated(comm, rank, g.get(), xfer, "inertia", Type::kFloat64, 3, inertia);
  write_replicated(comm, rank, g.get(), xfer, "bounding_radius", Type::kFloat64, 1, bounding);
  g.close("H5Gclose templates");
}

void write_walls(MPI_Comm comm, int rank, hid_t file, hid_t xfer, const core::State& s) {
  Handle g(H5Gcreate2(file, "walls", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
           "H5Gcreate2 walls");
  std::vector<std::string> names;
  std::vector<double> origin, velocity, origin_rb, force, torque, radius, radial, radius_rb, stiff,
      normal_force;
  auto add3 = [](std::vector<double>& v, const core::Vec3& x) {
    for (int c = 0; c < 3; ++c) v.push_back(x[c]);
  };
  for (const core::Wall& w : s.walls) {
    names.push_back(w.name);
    add3(origin, w.origin);
    add3(velocity, w.velocity);
    add3(origin_rb, w.origin_at_rebuild);
    add3(force, w.force);
    add3(torque, w.torque);
    radius.push_back(w.radius);
    radial.push_back(w.radial_velocity);
    radius_rb.push_back(w.radius_at_rebuild);
    stiff.push_back(w.contact_stiffness);
    normal_force.push_back(w.normal_force);
  }
  h5::write_string_attribute(g.get(), "names", joined_lines(names));
  write_replicated(comm, rank, g.get(), xfer, "origin", Type::kFloat64, 3, origin);
  write_replicated(comm, rank, g.get(), xfer, "velocity", Type::kFloat64, 3, velocity);
  write_replicated(comm, rank, g.get(), xfer, "origin_at_rebuild", Type::kFloat64, 3, origin_rb);
  write_replicated(comm, rank, g.get(), xfer, "force", Type::kFloat64, 3, force);
  write_replicated(comm, rank, g.get(), xfer, "torque", Type::kFloat64, 3, torque);
  write_replicated(comm, rank, g.get(), xfer, "radius", Type::kFloat64, 1, radius);
  write_replicated(comm, rank, g.get(), xfer, "radial_velocity", Type::kFloat64, 1, radial);
  write_replicated(comm, rank, g.get(), xfer, "radius_at_rebuild", Type::kFloat64, 1, radius_rb);
  write_replicated(comm, rank, g.get(), xfer, "contact_stiffness", Type::kFloat64, 1, stiff);
  write_replicated(comm, rank, g.get(), xfer, "normal_force", Type::kFloat64, 1, normal_force);
  g.close("H5Gclose walls");
}

std::vector<double> measures_row(const core::Measures& m) {
  return {static_cast<double>(m.bodies),
          static_cast<double>(m.contacts),
          static_cast<double>(m.wall_contacts),
          static_cast<double>(m.candidate_pairs),
          m.kinetic_energy,
          m.mean_unbalanced_force,
          m.mean_contact_force,
          m.max_contact_force,
          m.unbalanced_ratio,
          m.coordination,
          m.max_speed,
          m.imbalance};
}

void write_case(MPI_Comm comm, int rank, hid_t file, hid_t xfer, const CaseProgress& p) {
  Handle g(H5Gcreate2(file, "case", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
           "H5Gcreate2 case");
  h5::write_attribute(g.get(), "stage", Type::kInt64, &p.stage);
  h5::write_string_attribute(g.get(), "stage_name", p.stage_name);
  h5::write_attribute(g.get(), "stage_steps", Type::kInt64, &p.stage_steps);
  h5::write_attribute(g.get(), "stage_time", Type::kFloat64, &p.stage_time);
  h5::write_attribute(g.get(), "stage_wall_seconds", Type::kFloat64, &p.stage_wall_seconds);
  h5::write_attribute(g.get(), "wall_seconds", Type::kFloat64, &p.wall_seconds);
  h5::write_attribute(g.get(), "jobs", Type::kInt64, &p.jobs);

  std::vector<std::string> names, reasons;
  std::vector<std::int64_t> steps;
  std::vector<double> time, wall, measures;
  for (const CompletedStage& c : p.completed) {
    names.push_back(c.name);
    reasons.push_back(c.end_reason);
    steps.push_back(c.steps);
    time.push_back(c.time);
    wall.push_back(c.wall_seconds);
    const std::vector<double> row = measures_row(c.final);
    measures.insert(measures.end(), row.begin(), row.end());
  }
  h5::write_string_attribute(g.get(), "completed_names", joined_lines(names));
  h5::write_string_attribute(g.get(), "completed_end_reasons", joined_lines(reasons));
  write_replicated(comm, rank, g.get(), xfer, "completed_steps", Type::kInt64, 1, steps);
  write_replicated(comm, rank, g.get(), xfer, "completed_time", Type::kFloat64, 1, time);
  write_replicated(comm, rank, g.get(), xfer, "completed_wall_seconds", Type::kFloat64, 1, wall);
  write_replicated(comm, rank, g.get(), xfer, "completed_measures", Type::kFloat64, 12, measures);

  std::vector<std::int64_t> sel_first{0}, sel_gid;
  for (const auto& gids : p.selection_gids) {
    sel_gid.insert(sel_gid.end(), gids.begin(), gids.end());
    sel_first.push_back(static_cast<std::int64_t>(sel_gid.size()));
  }
  h5::write_string_attribute(g.get(), "selection_names", joined_lines(p.selection_names));
  write_replicated(comm, rank, g.get(), xfer, "selection_first", Type::kInt64, 1, sel_first);
  write_replicated(comm, rank, g.get(), xfer, "selection_gid", Type::kInt64, 1, sel_gid);
  const std::int64_t cols =
      p.report_rows.empty() ? 0 : static_cast<std::int64_t>(p.report_rows.front().size());
  std::vector<double> rows;
  for (const auto& row : p.report_rows) {
    DEM_CHECK(static_cast<std::int64_t>(row.size()) == cols, "report row of ", row.size(),
              " values for ", cols, " columns");
    rows.insert(rows.end(), row.begin(), row.end());
  }
  h5::write_attribute(g.get(), "report_columns", Type::kInt64, &cols);
  h5::write_string_attribute(g.get(), "report_events", p.report_events);
  write_replicated(comm, rank, g.get(), xfer, "report_rows", Type::kFloat64,
                   std::max<std::int64_t>(cols, 1), rows);
  write_replicated(comm, rank, g.get(), xfer, "report_reference", Type::kFloat64, 8,
                   p.report_reference);

  std::vector<std::string> files;
  std::vector<std::int64_t> snap_step;
  std::vector<double> snap_time;
  for (const SnapshotEntry& e : p.snapshots) {
    files.push_back(e.file);
    snap_step.push_back(e.step);
    snap_time.push_back(e.time);
  }
  h5::write_string_attribute(g.get(), "snapshot_files", joined_lines(files));
  write_replicated(comm, rank, g.get(), xfer, "snapshot_step", Type::kInt64, 1, snap_step);
  write_replicated(comm, rank, g.get(), xfer, "snapshot_time", Type::kFloat64, 1, snap_time);
  g.close("H5Gclose case");
}

// This rank's records, before routing.
struct LocalRecords {
  std::vector<par::BodyRecord> bodies;
  std::vector<PebbleReferenceRecord> pebbles;
  std::vector<ContactRecord> contacts;
  std::vector<WallContactRecord> wall_contacts;
  std::vector<BondRecord> bonds;
  std::vector<BondBreakRecord> breaks;
  std::int64_t gid_max = 0;
};

LocalRecords collect(const core::State& s) {
  LocalRecords l;
  const core::BodyStore& bd = s.bodies;
  const core::PebbleStore& pb = s.pebbles;
  const auto owned = [&](int pebble) {
    return static_cast<std::size_t>(pb.body[pebble]) < bd.n_owned;
  };
  l.bodies.reserve(bd.n_owned);
  l.pebbles.reserve(pb.n_owned);
  for (std::size_t b = 0; b < bd.n_owned; ++b) {
    l.bodies.push_back(par::pack_body(bd, b));
    l.gid_max = std::max(l.gid_max, bd.gid[b]);
  }
  for (std::size_t i = 0; i < pb.n_owned; ++i) {
    PebbleReferenceRecord r{pb.key[i], {}};
    put(r.x, s.pebble_x_rebuild[i]);
    l.pebbles.push_back(r);
  }
  // Touching pairs in key order (as core::save_histories, without its copy). A pair spanning
  // two ranks is held on both: the owner of its side-1 body writes it.
  const core::PairList& pl = s.pairs;
  l.contacts.reserve(
      static_cast<std::size_t>(std::count(pl.touching.begin(), pl.touching.end(), 1)));
  for (const int i : pl.key_order) {
    if (!owned(i)) continue;
    for (int p = pl.first[i]; p < pl.first[i + 1]; ++p)
      if (pl.touching[p])
        l.contacts.push_back(to_record(core::KeyedHistory{pb.key[i], pb.key[pl.partner[p]],
                                                          pl.history[p]}));
  }
  for (const core::KeyedWallHistory& h : core::save_wall_histories(s.wall_contacts, pb))
    l.wall_contacts.push_back(to_record(h));
  const core::BondList& bl = s.bonds;
  for (std::size_t k = 0; k < bl.size(); ++k)  // likewise for a bond
    if (owned(bl.pebble1[k])) l.bonds.push_back(to_record(bl.bonds[k]));
  for (const core::BondBreak& b : s.bond_breaks) l.breaks.push_back(to_record(b));
  return l;
}

template <typename R>
bool by_keys(const R& a, const R& b) {
  return a.key1 != b.key1 ? a.key1 < b.key1 : a.key2 < b.key2;
}

void write_file(MPI_Comm comm, int rank, const fs::path& path, const core::State& s,
                const CaseProgress& p, LocalRecords local) {
  std::int64_t gid_max = local.gid_max;
  h5::mpi_ok(MPI_Allreduce(MPI_IN_PLACE, &gid_max, 1, MPI_INT64_T, MPI_MAX, comm), "MPI_Allreduce");
  const auto bodies = route_to_writer(
      comm, std::move(local.bodies), gid_max, [](const par::BodyRecord& r) { return r.gid; },
      [](const par::BodyRecord& a, const par::BodyRecord& b) { return a.gid < b.gid; });
  const auto pebbles = route_to_writer(
      comm, std::move(local.pebbles), gid_max,
      [](const PebbleReferenceRecord& r) { return r.key >> 16; },
      [](const PebbleReferenceRecord& a, const PebbleReferenceRecord& b) { return a.key < b.key; });
  const auto contacts = route_to_writer(
      comm, std::move(local.contacts), gid_max, [](const ContactRecord& r) { return r.key1 >> 16; },
      by_keys<ContactRecord>);
  const auto walls = route_to_writer(
      comm, std::move(local.wall_contacts), gid_max,
      [](const WallContactRecord& r) { return r.pebble_key >> 16; },
      [](const WallContactRecord& a, const WallContactRecord& b) {
        return a.pebble_key != b.pebble_key ? a.pebble_key < b.pebble_key : a.wall < b.wall;
      });
  const auto bonds = route_to_writer(
      comm, std::move(local.bonds), gid_max, [](const BondRecord& r) { return r.key1 >> 16; },
      by_keys<BondRecord>);
  auto breaks = gather_on_root(comm, local.breaks);
  std::sort(breaks.begin(), breaks.end(), [](const BondBreakRecord& a, const BondBreakRecord& b) {
    return a.time != b.time ? a.time < b.time : by_keys(a, b);
  });

  h5::ParallelFile file(comm, path.string());
  const hid_t f = file.get();
  const hid_t x = file.transfer();
  int size = 1;
  h5::mpi_ok(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  const std::int64_t schema = kCheckpointSchema, ranks = size, step = s.step, rebuilds = s.rebuilds;
  h5::write_string_attribute(f, "format", kCheckpointFormat);
  h5::write_attribute(f, "schema_version", Type::kInt64, &schema);
  h5::write_string_attribute(f, "code_version", DEM_CODE_VERSION);
  h5::write_string_attribute(f, "case_name", p.case_name);
  h5::write_string_attribute(f, "config_hash", p.config_hash);
  h5::write_attribute(f, "step", Type::kInt64, &step);
  h5::write_attribute(f, "time", Type::kFloat64, &s.time);
  h5::write_attribute(f, "dt", Type::kFloat64, &s.dt);
  h5::write_attribute(f, "dt_prev", Type::kFloat64, &s.dt_prev);
  h5::write_attribute(f, "dt_critical", Type::kFloat64, &s.dt_critical);
  h5::write_attribute(f, "rebuilds", Type::kInt64, &rebuilds);
  h5::write_attribute(f, "ranks", Type::kInt64, &ranks);

  std::vector<double> scratch;  // one column buffer for the whole file
  write_bodies(comm, f, x, bodies, scratch);
  write_pebble_reference(comm, f, x, pebbles, scratch);
  write_contacts(comm, f, x, contacts, scratch);
  write_wall_contacts(comm, f, x, walls, scratch);
  write_bonds(comm, f, x, bonds, scratch);
  write_bond_breaks(comm, f, x, breaks, scratch);
  write_templates(comm, rank, f, x, s);
  write_walls(comm, rank, f, x, s);
  write_case(comm, rank, f, x, p);

  const std::int64_t complete = 1;  // last: a file without it was cut short
  h5::write_attribute(f, "complete", Type::kInt64, &complete);
  file.close();
}

// Flushes a file (or folder) to the disk: a checkpoint must be on disk before `latest` names it.
void sync_to_disk(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(str("fsync ", path.string(), " failed"));
  }
  ::close(fd);
}

// Rank 0: `latest` names the new file; checkpoints older than the newest `keep` go.
void publish(const fs::path& dir, const fs::path& partial, const std::string& name, int keep) {
  sync_to_disk(partial);
  fs::rename(partial, dir / name);
  const fs::path tmp = dir / "latest.tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << name << '\n';
    out.flush();
    if (!out) throw std::runtime_error(str("cannot write ", tmp.string()));
  }
  fs::rename(tmp, dir / "latest");
  sync_to_disk(dir);  // the renames
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(kPrefix, 0) == 0 && e.path().extension() == ".h5") names.push_back(n);
    // A .partial left by a run that was killed while writing is never complete: remove it.
    if (n.rfind(kPrefix, 0) == 0 && n.size() > 8 && n.ends_with(".partial") && e.path() != partial)
      fs::remove(e.path());
  }
  std::sort(names.begin(), names.end());  // zero-padded steps: by step
  for (std::size_t k = 0; k + keep < names.size(); ++k)
    if (names[k] != name) fs::remove(dir / names[k]);
}

}  // namespace

CheckpointWritten write_checkpoint(MPI_Comm comm, const core::State& state,
                                   const CaseProgress& progress, const fs::path& dir, int keep) {
  const auto start = std::chrono::steady_clock::now();
  int rank = 0;
  h5::mpi_ok(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  DEM_CHECK(keep >= 1, "write_checkpoint: keep = ", keep);
  h5::run_on_root(comm, rank, [&] { fs::create_directories(dir); });
  const std::string name = checkpoint_name(state.step);
  const fs::path partial = dir / (name + ".partial");
  write_file(comm, rank, partial, state, progress, collect(state));
  h5::mpi_ok(MPI_Barrier(comm), "MPI_Barrier");  // every rank has closed the file
  CheckpointWritten written{dir / name, 0, 0.0};
  h5::run_on_root(comm, rank, [&] {
    publish(dir, partial, name, keep);
    written.bytes = static_cast<std::int64_t>(fs::file_size(written.path));
  });
  h5::mpi_ok(MPI_Bcast(&written.bytes, 1, MPI_INT64_T, 0, comm), "MPI_Bcast");
  written.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return written;
}

fs::path latest_checkpoint(const fs::path& dir) {
  const fs::path latest = dir / "latest";
  std::ifstream in(latest);
  std::string name;
  if (!in || !std::getline(in, name) || name.empty())
    throw core::InputError(str("--restart latest: no checkpoint in ", dir.string(), " (",
                               latest.string(),
                               " is missing or empty); run without --restart to start afresh"));
  return dir / name;
}

}  // namespace dem::io
