// Pass 1 (pair forces into the bodies' sums, walls and bonds into slots) and pass 2 (the
// canonical gather) of the time step
// (DESIGN.md "One time step"), and the wall reactions.
#pragma once
#include "core/interfaces.hpp"
#include "core/state.hpp"

namespace dem::core {

// The per-pair constants of the pair list just built: stiffness and dashpot coefficient
// (PairStiffness), the partner's body and R1 + R2.
void update_pair_constants(State& state);
// Pass 1: every pebble pair of the list, rows in the canonical order; a touching pair adds its
// force and moments into both bodies' sums (pairs.body_sum) and keeps the force.
void compute_pair_forces(State& state);
// Pass 1 for walls: every (owned pebble, wall) entry; matches touches to their histories.
void compute_wall_forces(State& state);
// Pass 1 for parallel bonds: every intact bond of the list; a failure is recorded and the bond
// carries nothing from then on.
void compute_bond_forces(State& state);
// Pass 2: each owned body takes its pair sums, adds its wall and bond slots in canonical order,
// then gravity. Fills bodies.f, .t.
void gather_forces(State& state);
// Exact global reaction force, torque and contact stiffness of every wall.
void reduce_wall_reactions(State& state, Collectives& collectives);
// Only what the servos act on: contact stiffness and normal force of the servo-controlled walls.
void reduce_servo_inputs(State& state, Collectives& collectives);

}  // namespace dem::core
