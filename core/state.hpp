// The simulation state of one rank: bodies (owned, then ghosts), pebbles, templates, materials,
// walls, neighbour lists with contact histories, and the clock. core/ functions act on it; the
// time step itself is advance() (core/advance.hpp).
#pragma once
#include <cstdint>
#include <vector>

#include "core/body_store.hpp"
#include "core/bond_list.hpp"
#include "core/cell_grid.hpp"
#include "core/clump_template.hpp"
#include "core/errors.hpp"
#include "core/material.hpp"
#include "core/pair_list.hpp"
#include "core/pebble_store.hpp"
#include "core/servo.hpp"
#include "core/wall_contact_list.hpp"
#include "core/walls.hpp"
#include "core/work_model.hpp"

namespace dem::core {

struct TimeStepControl {
  bool automatic = true;    // dt = safety * critical estimate, renewed at every rebuild
  double safety = 0.5;
  double fixed_dt = 0.0;    // used when !automatic
};

struct State {
  BodyStore bodies;
  PebbleStore pebbles;
  std::vector<ClumpTemplate> templates{sphere_template()};
  std::vector<Material> materials;
  std::vector<PairOverride> pair_overrides;
  ContactLawTable laws;
  std::vector<Wall> walls;
  std::vector<WallServo> servos;  // per wall (empty or inactive: not servo-controlled)
  PairList pairs;
  std::vector<BondModel> bond_models;
  BondList bonds;                       // parallel bonds held by this rank (and their histories)
  std::vector<BondBreak> bond_breaks;   // failures recorded on this rank since the run began
  WallContactList wall_contacts;
  CellGrid grid;
  std::vector<Vec3> pebble_x_rebuild;  // owned pebble positions at the last rebuild
  // Histories in transit during a rebuild: saved from the old lists, joined by those arriving
  // with migrating bodies (Halo::migrate), restored onto the new lists. Empty between rebuilds.
  std::vector<KeyedHistory> carried_histories;
  std::vector<KeyedWallHistory> carried_wall_histories;

  Vec3 gravity = Vec3::Zero();
  double skin = 0.0;
  double local_damping_override = -1.0;  // < 0: each material's own alpha
  // Static relaxation: each step starts from rest (the free velocity and spin components zeroed
  // before the kick), so it moves a body by F dt^2 / m (steepest descent) and no momentum builds
  // up. The velocity of that move, dt F / m, is kept until the next step's forces: incremental
  // springs (bonds, contact shear) integrate it, so they follow the bodies' moves (a quench that
  // zeroed it after the move left bonds blind to it). The stage loop brings the bodies to rest
  // at the end of a quenched stage (bring_to_rest).
  bool quench = false;
  TimeStepControl dt_control;
  double dt = 0.0;
  double dt_prev = 0.0;  // step before (leapfrog with a variable step)
  double dt_critical = 0.0;
  double time = 0.0;
  std::int64_t step = 0;
  std::int64_t rebuilds = 0;
  bool force_rebuild = true;
  // This rank's wall seconds in its own work (pebble positions, forces, gather, integration),
  // without the waits in collectives and halo exchanges: what a rebalance on measured time
  // compares across ranks (parallel/mpi_halo.hpp). A measurement, not state: neither hashed nor
  // checkpointed, and nothing in the dynamics reads it.
  double work_seconds = 0.0;
  WorkItems work_items;  // the items this rank's steps held (core/work_model.hpp), a measurement
  // Integrate the orientation of single spheres (PFC: "orientation tracking"). Off, a sphere's
  // quaternion keeps its initial value; nothing in the dynamics reads it (its one pebble sits at
  // its centre and its inertia is isotropic), only output does.
  bool track_sphere_orientation = true;
  // Reduce the full wall reactions over the ranks inside every advance() (unit tests). The stage
  // loop turns this off: servo walls then get only what the servo acts on each step, and the
  // full reactions are reduced when output is written.
  bool wall_reactions_every_step = true;
  FaultFlags faults;
};

}  // namespace dem::core
