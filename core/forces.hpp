// Pass 1 (pair forces into slots) and pass 2 (canonical gather) of the time step
// (DESIGN.md "One time step"), and the wall reactions.
#pragma once
#include "core/interfaces.hpp"
#include "core/state.hpp"

namespace dem::core {

// The per-pair constants of the pair list just built: stiffness and dashpot coefficient
// (PairStiffness), the partner's body and R1 + R2.
void update_pair_constants(State& state);
// Pass 1: every pebble pair of the list; a touching pair writes its force and contact point.
void compute_pair_forces(State& state);
// Pass 1 for walls: every (owned pebble, wall) entry; matches touches to their histories.
void compute_wall_forces(State& state);
// Pass 1 for parallel bonds: every intact bond of the list; a failure is recorded and the bond
// carries nothing from then on.
void compute_bond_forces(State& state);
// Pass 2: each owned body sums its slots in canonical order, then gravity. Fills bodies.f, .t.
void gather_forces(State& state);
// Exact global reaction force, torque and contact stiffness of every wall.
void reduce_wall_reactions(State& state, Collectives& collectives);
// Only what the servos act on: contact stiffness and normal force of the servo-controlled walls.
void reduce_servo_inputs(State& state, Collectives& collectives);

}  // namespace dem::core
