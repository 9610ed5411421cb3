// The run's ParaView snapshots: turns the state of this rank's owned pebbles into an
// io::SnapshotWriter record (collective: every rank calls it at the same step).
#pragma once
#include "cases/stage_loop.hpp"

namespace dem::cases {

void write_snapshot(RunContext& run);

}  // namespace dem::cases
