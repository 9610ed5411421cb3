// The run's ParaView snapshots: turns the state into an io::SnapshotWriter frame (pebbles,
// contacts, bonds, walls; cases/snapshot_records.hpp and snapshot_walls.hpp say who writes what)
// and writes it. Collective: every rank calls it at the same step. It first reduces this step's
// wall reactions (exact sums, as the stage loop does for a series row) so the walls carry the
// force of the snapshot's step.
#pragma once
#include "cases/stage_loop.hpp"

namespace dem::cases {

void write_snapshot(RunContext& run);

}  // namespace dem::cases
