// Checkpoints: one parallel HDF5 file holding all the state of a run (DESIGN.md invariant 3), so
// that a restart on the same or another rank count continues bit for bit.
//
// Writing is collective. The records of the owned bodies, the rebuild reference of their pebbles,
// contact and wall-contact histories and bonds are routed to the rank that writes their part of
// the file (ranks take increasing ranges of global ids), sorted by key, and written in contiguous
// slabs at exclusive-scan offsets, so the datasets have the same content whatever the rank count.
// Replicated data (templates, walls, bond breaks, the case's progress) is written by rank 0. The
// file is written as `<name>.partial`, closed by every rank, renamed by rank 0, and only then is
// `latest` (a one-line text file naming the newest complete checkpoint) replaced, through a
// temporary file and a rename; the root attribute `complete` = 1 is the last thing written
// before the close. Older checkpoints beyond the newest `keep` are removed. A crash at any moment
// leaves the previous complete checkpoint and `latest` as they were.
//
// Reading: every rank reads the whole file (as every rank builds the whole initial state; the
// first migration keeps what it owns) and checks all of it before anything is changed: a file
// that is missing, empty, not HDF5, truncated, incomplete, of another schema, of another case or
// config, or whose datasets are missing, of the wrong type or shape, or inconsistent (ids out of
// range, duplicate global ids) is refused with a core::InputError naming the file and the fault.
//
// Layout (schema 2; N bodies, P pebbles, C contacts, W wall entries, B bonds, K breaks, T
// templates, Q template pebbles, L walls; float64 unless noted; docs/OUTPUTS.md has the table):
//   /            attrs format, schema_version, complete, code_version, case_name, config_hash,
//                step, time, dt, dt_prev, dt_critical, rebuilds, ranks (of the writer)
//   /bodies      gid (N, int64), x (N×3), q (N×4: w x y z), v, w, angmom, inertia,
//                f_applied, t_applied (N×3), mass, scale (N), template, material (N, int32),
//                dof (N, uint8)
//   /pebble_reference  key (P, int64), x (P×3): owned pebble positions at the last rebuild
//   /contacts    key1, key2 (C, int64), fs (C×3), fn (C), flags (C, uint8)
//   /wall_contacts  pebble_key (W, int64), wall (W, int32), n_touch (W, uint8),
//                fs (W×12: 4 touches × 3), fn (W×4), normal (W×12), flags (W×4, uint8)
//   /bonds       key1, key2 (B, int64), model (B, int32), state (B, uint8), fs, mb, normal
//                (B×3), fn, mt (B)
//   /bond_breaks time (K), key1, key2 (K, int64), mode (K, uint8), sigma, tau (K), point (K×3)
//   /templates   attr names (one per line); pebble_first (T+1, int64), pebble_pos (Q×3),
//                pebble_radius (Q), volume (T), inertia (T×3), bounding_radius (T)
//   /walls       attr names (one per line); origin, velocity, origin_at_rebuild, force, torque
//                (L×3), radius, radial_velocity, radius_at_rebuild, contact_stiffness,
//                normal_force (L)
//   /case        attrs stage, stage_name, stage_steps, stage_time, stage_wall_seconds,
//                wall_seconds, jobs, completed_names, completed_end_reasons, selection_names,
//                snapshot_files (one per line); datasets completed_steps (S, int64),
//                completed_time, completed_wall_seconds (S), completed_measures (S×12),
//                completed_rms_speed (S; optional: older files lack it, read as NaN),
//                stage_rest_mark (1×4, optional: the running stage's stop_wall_rest
//                window index and the wall's reference point then), travel_from (K×4,
//                optional: stop_wall_travel references, stage index and point),
//                selection_first (nsel+1, int64), selection_gid (int64),
//                report_rows (R×report_columns; attrs report_columns, report_events (JSON)),
//                report_reference (M×8, optional: footing report), snapshot_step (int64), snapshot_time
#pragma once
#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/advance.hpp"
#include "core/measures.hpp"
#include "core/state.hpp"
#include "io/snapshot_writer.hpp"

namespace dem::io {

inline constexpr std::int64_t kCheckpointSchema = 2;
inline constexpr const char* kCheckpointFormat = "geogrid-dem checkpoint";

// A finished stage, as summary.json reports it.
struct CompletedStage {
  std::string name, end_reason;
  std::int64_t steps = 0;
  double time = 0.0, wall_seconds = 0.0;
  core::Measures final;
};

// Where the case stands, beside the core state.
struct CaseProgress {
  std::string case_name, config_hash;
  std::int64_t stage = 0;        // the stage running or next to run; = stage count: all done
  std::string stage_name;        // of that stage ("" when all are done)
  std::int64_t stage_steps = 0;  // steps done in it; 0: it has not started (its set-up is due)
  double stage_time = 0.0;       // simulated seconds done in it (the stage loop's running sum)
  double stage_wall_seconds = 0.0;
  std::vector<double> stage_rest_mark;     // 4 values: stop_wall_rest window index and mark; or empty
  std::vector<CompletedStage> completed;
  std::vector<std::string> selection_names;
  std::vector<std::vector<std::int64_t>> selection_gids;  // sorted
  std::vector<std::vector<double>> report_rows;  // the reports' time series (equal widths)
  std::string report_events = "[]";  // JSON array: the fabric records taken so far
  // The footing report's per-body reference (gid, x, y, z, qw, qx, qy, qz per body, gid order)
  // taken as its load stage began; empty before or without one.
  std::vector<double> report_reference;
  // stop_wall_travel references: stage index, x, y, z per stage whose travel counts from an
  // earlier stage's start (4 values each).
  std::vector<double> travel_from;
  std::vector<SnapshotEntry> snapshots;
  double wall_seconds = 0.0;  // wall time of the run so far, over all its jobs
  std::int64_t jobs = 1;      // runs that made it: 1 + restarts
};

struct CheckpointWritten {
  std::filesystem::path path;
  std::int64_t bytes = 0;
  double seconds = 0.0;  // wall time of the whole write, rename and prune
};

// Collective. dir is created if missing; keep >= 1 complete checkpoints stay.
CheckpointWritten write_checkpoint(MPI_Comm comm, const core::State& state,
                                   const CaseProgress& progress, const std::filesystem::path& dir,
                                   int keep);

// `<dir>/latest` resolved to the checkpoint it names; InputError if there is none.
std::filesystem::path latest_checkpoint(const std::filesystem::path& dir);

// What the restarting run checks the file against.
struct CheckpointExpectation {
  std::string case_name, config_hash;
  bool allow_config_change = false;  // a different config hash is then a warning, not an error
  std::vector<std::string> stage_names;
  bool keep_bond_breaks = true;  // the log of breaks goes to one rank (rank 0)
};

// Reads a checkpoint into a state built from the same config (bodies, histories, bonds, breaks,
// templates, walls' motion, clock) and returns the progress; `reference` gets the rebuild
// reference for core::rebuild_for_restart. Every rank calls it; throws InputError, leaving the
// state unchanged, when the file is wrong. warnings: lines for the user (rank 0 prints them).
CaseProgress read_checkpoint(const std::filesystem::path& file,
                             const CheckpointExpectation& expect, core::State& state,
                             core::RebuildReference& reference, std::vector<std::string>& warnings);

// `dem info`: what a checkpoint holds, as text (one process; InputError when unreadable).
std::string describe_checkpoint(const std::filesystem::path& file);

}  // namespace dem::io
