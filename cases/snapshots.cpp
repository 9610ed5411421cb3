#include "cases/snapshots.hpp"

#include "cases/snapshot_records.hpp"
#include "cases/snapshot_walls.hpp"
#include "core/forces.hpp"

namespace dem::cases {

void write_snapshot(RunContext& run) {
  if (!run.snapshots) return;
  core::State& s = run.state;
  core::reduce_wall_reactions(s, run.collectives);  // the stage loop does so at series rows only
  const Box box = pebble_box(s, run.collectives);
  const PebbleRecords pebbles = pebble_records(s);
  const ContactRecords contacts = contact_records(s);
  const BondRecords bonds = bond_records(s);
  const WallRecords walls =
      run.collectives.rank() == 0 ? wall_records(s.walls, box) : WallRecords{};
  run.snapshots->write({pebbles.view(), contacts.view(), bonds.view(), walls.view()}, s.step,
                       s.time);
}

}  // namespace dem::cases
