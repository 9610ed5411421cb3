// Time series of snapshots for ParaView: one parallel HDF5 file per snapshot holding pebbles,
// contacts, bonds and wall triangles, and one XDMF temporal collection per kind that indexes
// them (docs/OUTPUTS.md "Snapshots for ParaView" lists every dataset).
//
// Each write() is collective over the communicator. Every rank passes its own records of each
// kind (io/snapshot_frame.hpp says which rank gives which); they land in the file in rank order,
// each rank's block in the order given, at the offset of an exclusive scan of 64-bit counts (a
// rank with none takes part with an empty selection). The file is written as `<name>.partial` and
// renamed by rank 0 once every rank has closed it, then rank 0 rewrites the index files through
// temporary files and renames, so a crash never leaves a half-written snapshot or index under its
// final name. Paths inside an index are relative to it, so the output folder can be moved or
// copied as a whole. A snapshot with no records of a kind is written but left out of that kind's
// index (ParaView's XDMF reader fails on an empty grid); a kind with no records in any snapshot
// has no index file (the pebble index is always written).
//
// File layout (float64 unless noted; N pebbles, C contacts, B bonds, T wall triangles, over all
// ranks); root attributes step (int64) and time (float64, s):
//   /position N×3 [m], /radius N [m], /velocity N×3 [m/s], /angular_velocity N×3 [rad/s],
//   /body_gid N int64, /rotation_angle N [degrees] (only if given);
//   /contacts/ends 2C×3 [m] (rows 2c, 2c+1: the ends of contact c), /contacts/normal_force C [N],
//   /contacts/shear_force C [N], /contacts/force C×3 [N], /contacts/point C×3 [m],
//   /contacts/wall C int32 (-1: pebble pair);
//   /bonds/ends 2B×3 [m], /bonds/normal_force B [N], /bonds/axial_strain B, /bonds/broken B
//   uint8, /bonds/state B uint8;
//   /walls/corners 3T×3 [m], /walls/wall T int32, /walls/force T×3 [N].
// Index files: `<basename>.xdmf` (pebbles, Polyvertex), and `contacts.xdmf`, `bonds.xdmf`
// (Polyline, 2 nodes) and `walls.xdmf` (Triangle), prefixed `<basename>_` unless the basename is
// the default "pebbles" (so two series can share a folder).
//
// Lifetime: the writer keeps the list of snapshots it wrote (sorted by step, one per step: a step
// written again replaces the earlier entry); a restarted run hands back the earlier entries with
// adopt_existing(), which reads from each file what it holds of every kind (files from before
// contacts, bonds and walls were written hold only pebbles). The communicator must outlive the
// writer. Errors: inconsistent input on any rank throws core::InvariantError on every rank; a
// missing or wrong adopted file throws core::InputError on every rank; a failed HDF5, MPI or file
// system call throws std::runtime_error naming the call.
#pragma once
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1  // the deprecated C++ bindings warn under -Wextra
#endif
#include <mpi.h>

#include <filesystem>
#include <string>
#include <vector>

#include "io/snapshot_frame.hpp"

namespace dem::io {

class SnapshotWriter {
 public:
  // Collective: rank 0 creates out_dir if it is missing. basename must be a plain file name part
  // (no path separator).
  SnapshotWriter(MPI_Comm comm, std::filesystem::path out_dir, std::string basename = "pebbles");

  // Collective: writes `<basename>_<step, 9 digits>.h5` and rewrites the index files. step and
  // time must be the same on every rank; step >= 0. Either every rank that owns pebbles gives
  // rotation angles or none does.
  void write(const SnapshotFrame& frame, long step, double time);
  void write(const PebbleSnapshot& pebbles, long step, double time) {
    write(SnapshotFrame{pebbles, {}, {}, {}}, step, time);
  }

  // Collective: takes over snapshots written by an earlier run into the same folder (for a
  // restart), after rank 0 has checked that each file exists and holds the step it is listed
  // with. The index files are rewritten by the next write().
  void adopt_existing(const std::vector<SnapshotEntry>& entries);

  std::vector<SnapshotEntry> entries() const;                                   // sorted by step
  const std::vector<IndexedSnapshot>& snapshots() const { return snapshots_; }  // sorted by step
  const std::filesystem::path& out_dir() const { return out_dir_; }
  std::filesystem::path xdmf_path(SnapshotKind kind = SnapshotKind::kPebbles) const;
  std::string file_name(long step) const;  // `<basename>_<step padded to 9 digits>.h5`

 private:
  // Keeps one snapshot per step, sorted by step.
  static void insert(std::vector<IndexedSnapshot>& snapshots, IndexedSnapshot snapshot);
  void write_indexes(const std::vector<IndexedSnapshot>& snapshots) const;  // rank 0 only

  MPI_Comm comm_;
  int rank_ = 0;
  std::filesystem::path out_dir_;
  std::string basename_;
  std::vector<IndexedSnapshot> snapshots_;  // sorted by step
};

}  // namespace dem::io
