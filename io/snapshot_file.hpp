// One snapshot file (io/snapshot_layout.hpp): the collective check of a frame, the collective
// parallel write, and the probe of a file written earlier (for a restarted run).
#pragma once
#include <filesystem>

#include "io/snapshot_layout.hpp"

namespace dem::io::snapshot {

using FieldMasks = std::array<std::uint32_t, kKindCount>;  // per kind: bit f = field f written

// Collective: checks every rank's spans (sizes agree with the record count of each kind; an
// optional field given by every rank that has records of its kind, or by none), step >= 0 and
// time finite and the same on every rank. Throws core::InvariantError on every rank if not.
// Returns the fields each kind will have in the file.
FieldMasks agree_on_frame(MPI_Comm comm, const SnapshotFrame& frame, long step, double time);

// Collective: writes the frame to `path` (created or truncated), every kind at exclusive-scan
// offsets, and the root attributes step and time. Returns what the file holds.
FileContents write_snapshot_file(MPI_Comm comm, const std::filesystem::path& path,
                                 const SnapshotFrame& frame, const FieldMasks& fields, long step,
                                 double time);

// One rank: checks that `dir / entry.file` is a snapshot of entry.step and reads what it holds. A
// group missing from the file (written before that kind existed) counts as no records. Throws
// core::InputError naming the file for a missing file, dataset or attribute, a wrong step or
// inconsistent dataset shapes.
FileContents probe_snapshot_file(const std::filesystem::path& dir, const SnapshotEntry& entry);

}  // namespace dem::io::snapshot
