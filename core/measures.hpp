// Global measurements of the state, all reduced exactly (same bits on any rank count):
// kinetic energy, the bodies' rms speed (a stage's stop_speed), PFC's unbalanced-force ratio
// (mean unbalanced body force / mean contact force, the paper's equilibrium criterion, 1e-5),
// mean and max contact force, contact counts and the coordination number. A contact between two
// pebbles is counted once, on the rank that owns the pebble with the lower key; a wall contact on
// the owner of its pebble.
#pragma once
#include <cstdint>
#include <string>

#include "core/interfaces.hpp"
#include "core/state.hpp"

namespace dem::core {

struct Measures {
  std::int64_t bodies = 0;          // free (not fully fixed) bodies
  std::int64_t contacts = 0;        // touching pebble pairs
  std::int64_t wall_contacts = 0;   // touching pebble-wall contacts
  std::int64_t candidate_pairs = 0; // pebble pairs in the neighbour list (within reach)
  double kinetic_energy = 0.0;      // translational + rotational, J (half-step velocities)
  double mean_unbalanced_force = 0.0;
  double mean_contact_force = 0.0;  // over pebble-pebble and pebble-wall contacts
  double max_contact_force = 0.0;
  double unbalanced_ratio = 0.0;    // mean unbalanced / mean contact force (inf without contacts)
  double coordination = 0.0;        // 2 * contacts / bodies
  double max_speed = 0.0;
  double rms_speed = 0.0;           // sqrt(sum m v^2 / sum m) over free bodies, m/s (0 if none)
  double imbalance = 1.0;          // max / mean owned pebbles per rank
};

Measures measure(const State& state, Collectives& collectives);

// Hash of the full state of every body (gid, position, orientation, velocity, angular velocity,
// exact bits), combined order-independently, so it equals the hash of the records sorted by
// global id and is the same on any rank count (DESIGN.md invariant 2).
std::string state_hash(const State& state, Collectives& collectives);

}  // namespace dem::core
