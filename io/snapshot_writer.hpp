// Time series of pebble snapshots for ParaView: one parallel HDF5 file per snapshot and one
// XDMF temporal collection that indexes all of them.
//
// Each write() is collective over the communicator. Every rank passes its owned pebbles only; the
// records land in the file in rank order, each rank's block in the order given, at the offset of
// an exclusive scan of 64-bit counts (a rank with no pebbles takes part with an empty selection).
// The file is written as `<name>.partial` and renamed by rank 0 once every rank has closed it,
// then rank 0 rewrites `<basename>.xdmf` through a temporary file and a rename, so a crash never
// leaves a half-written snapshot or index under its final name. Paths inside the index are
// relative to it, so the output folder can be moved or copied as a whole. A snapshot with no
// pebbles at all is written but left out of the index (ParaView's XDMF reader fails on it).
//
// File layout (all float64 unless noted, N = pebbles over all ranks):
//   /position N×3 [m], /radius N [m], /velocity N×3 [m/s], /angular_velocity N×3 [rad/s],
//   /body_gid N int64, /rotation_angle N [degrees] (only if given), root attributes step (int64)
//   and time (float64, s).
//
// Lifetime: the writer keeps the list of snapshots it wrote (sorted by step, one per step: a step
// written again replaces the earlier entry); a restarted run hands back the earlier entries with
// adopt_existing(). The communicator must outlive the writer. Errors: inconsistent input on any
// rank throws core::InvariantError on every rank; a missing or wrong adopted file throws
// core::InputError on every rank; a failed HDF5, MPI or file system call throws
// std::runtime_error naming the call.
#pragma once
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1  // the deprecated C++ bindings warn under -Wextra
#endif
#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace dem::io {

// This rank's owned pebbles, structure of arrays. The spans are only read during write().
struct PebbleSnapshot {
  std::span<const std::int64_t> body_gid;
  std::span<const double> position;          // 3 per pebble, xyz [m]
  std::span<const double> radius;            // [m]
  std::span<const double> velocity;          // 3 per pebble [m/s]
  std::span<const double> angular_velocity;  // 3 per pebble [rad/s]
  std::span<const double> rotation_angle;    // 1 per pebble [degrees]; empty: not written
};

// One snapshot of the series. `file` is relative to the output folder (normally a bare name).
struct SnapshotEntry {
  long step = 0;
  double time = 0.0;  // [s]
  std::string file;
};

class SnapshotWriter {
 public:
  // Collective: rank 0 creates out_dir if it is missing. basename must be a plain file name part
  // (no path separator).
  SnapshotWriter(MPI_Comm comm, std::filesystem::path out_dir, std::string basename = "pebbles");

  // Collective: writes `<basename>_<step, 9 digits>.h5` and rewrites `<basename>.xdmf`. step and
  // time must be the same on every rank; step >= 0. Either every rank that owns pebbles gives
  // rotation angles or none does.
  void write(const PebbleSnapshot& snapshot, long step, double time);

  // Collective: takes over snapshots written by an earlier run into the same folder (for a
  // restart), after rank 0 has checked that each file exists and holds the step it is listed
  // with. The index is rewritten by the next write().
  void adopt_existing(const std::vector<SnapshotEntry>& entries);

  std::vector<SnapshotEntry> entries() const {  // sorted by step
    std::vector<SnapshotEntry> entries;
    for (const Grid& grid : grids_) entries.push_back(grid.entry);
    return entries;
  }
  const std::filesystem::path& out_dir() const { return out_dir_; }
  std::filesystem::path xdmf_path() const { return out_dir_ / (basename_ + ".xdmf"); }
  std::string file_name(long step) const;  // `<basename>_<step padded to 9 digits>.h5`

 private:
  // One snapshot in the index: its entry and what the XDMF needs to know about its file.
  struct Grid {
    SnapshotEntry entry;
    std::int64_t count = 0;  // pebbles over all ranks
    bool has_rotation_angle = false;
  };

  static void insert_grid(std::vector<Grid>& grids, Grid grid);  // keeps one per step, sorted
  void write_xdmf(const std::vector<Grid>& grids) const;         // rank 0 only

  MPI_Comm comm_;
  int rank_ = 0;
  std::filesystem::path out_dir_;
  std::string basename_;
  std::vector<Grid> grids_;  // sorted by step
};

}  // namespace dem::io
