#include "io/snapshot_writer.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <utility>

#include "core/errors.hpp"
#include "io/hdf5_util.hpp"
#include "io/snapshot_file.hpp"
#include "io/snapshot_xdmf.hpp"

namespace dem::io {

namespace fs = std::filesystem;
using core::str;
using h5::mpi_ok;
using h5::run_on_root;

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

std::filesystem::path SnapshotWriter::xdmf_path(SnapshotKind kind) const {
  if (kind == SnapshotKind::kPebbles) return out_dir_ / (basename_ + ".xdmf");
  const std::string name = snapshot::kind_layout(static_cast<int>(kind)).name;
  return out_dir_ / ((basename_ == "pebbles" ? name : basename_ + '_' + name) + ".xdmf");
}

std::vector<SnapshotEntry> SnapshotWriter::entries() const {
  std::vector<SnapshotEntry> entries;
  for (const IndexedSnapshot& snapshot : snapshots_) entries.push_back(snapshot.entry);
  return entries;
}

void SnapshotWriter::insert(std::vector<IndexedSnapshot>& snapshots, IndexedSnapshot snapshot) {
  const auto at =
      std::lower_bound(snapshots.begin(), snapshots.end(), snapshot.entry.step,
                       [](const IndexedSnapshot& s, long step) { return s.entry.step < step; });
  if (at != snapshots.end() && at->entry.step == snapshot.entry.step)
    *at = std::move(snapshot);
  else
    snapshots.insert(at, std::move(snapshot));
}

void SnapshotWriter::write(const SnapshotFrame& frame, long step, double time) {
  const snapshot::FieldMasks fields = snapshot::agree_on_frame(comm_, frame, step, time);
  const std::string name = file_name(step);
  const fs::path final_path = out_dir_ / name;
  const fs::path partial_path = out_dir_ / (name + ".partial");
  const snapshot::FileContents contents =
      snapshot::write_snapshot_file(comm_, partial_path, frame, fields, step, time);
  mpi_ok(MPI_Barrier(comm_), "MPI_Barrier");  // every rank has closed the file

  std::vector<IndexedSnapshot> snapshots = snapshots_;
  insert(snapshots, IndexedSnapshot{SnapshotEntry{step, time, name}, contents});
  run_on_root(comm_, rank_, [&] {
    fs::rename(partial_path, final_path);
    write_indexes(snapshots);
  });
  snapshots_ = std::move(snapshots);
}

void SnapshotWriter::adopt_existing(const std::vector<SnapshotEntry>& entries) {
  constexpr std::size_t kPerEntry = 2 * kSnapshotKinds;  // count and field bits of each kind
  std::vector<std::int64_t> contents(kPerEntry * entries.size(), 0);
  run_on_root(comm_, rank_, [&] {
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const snapshot::FileContents held = snapshot::probe_snapshot_file(out_dir_, entries[i]);
      for (std::size_t k = 0; k < held.size(); ++k) {
        contents[kPerEntry * i + 2 * k] = held[k].count;
        contents[kPerEntry * i + 2 * k + 1] = held[k].fields;
      }
    }
  });
  mpi_ok(MPI_Bcast(contents.data(), static_cast<int>(contents.size()), MPI_INT64_T, 0, comm_),
         "MPI_Bcast (adopted snapshots)");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    IndexedSnapshot adopted{entries[i], {}};
    for (std::size_t k = 0; k < adopted.contents.size(); ++k)
      adopted.contents[k] = {contents[kPerEntry * i + 2 * k],
                             static_cast<std::uint32_t>(contents[kPerEntry * i + 2 * k + 1])};
    insert(snapshots_, std::move(adopted));
  }
}

void SnapshotWriter::write_indexes(const std::vector<IndexedSnapshot>& snapshots) const {
  for (int k = 0; k < kSnapshotKinds; ++k) {
    const auto kind = static_cast<SnapshotKind>(k);
    const fs::path index = xdmf_path(kind);
    const bool any = std::any_of(snapshots.begin(), snapshots.end(), [k](const auto& s) {
      return s.contents[static_cast<std::size_t>(k)].count > 0;
    });
    if (any || kind == SnapshotKind::kPebbles) {
      snapshot::replace_file(index, snapshot::xdmf_index(k, index.stem().string(), snapshots));
    } else {
      fs::remove(index);  // an index left by an earlier run in this folder would lie
    }
  }
}

}  // namespace dem::io
