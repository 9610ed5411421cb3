// This rank's records for a snapshot (io/snapshot_frame.hpp), made from the state after a step:
// its owned pebbles; the contacts that touch this step whose side 1 it owns (a pebble pair by the
// owner of pebble 1's body, since a pair across two ranks is held on both; a wall contact by the
// pebble's owner, the only rank that holds it); the bonds whose pebble 1 body it owns. Lines run
// between the pebble centres the forces were computed at (PebbleStore::x). Each struct owns its
// arrays; view() lends them to the writer.
#pragma once
#include <cstdint>
#include <vector>

#include "core/state.hpp"
#include "io/snapshot_frame.hpp"

namespace dem::cases {

inline void append(std::vector<double>& out, const core::Vec3& v) {
  out.insert(out.end(), {v.x(), v.y(), v.z()});
}

struct PebbleRecords {
  std::vector<std::int64_t> gid;
  std::vector<double> position, radius, velocity, spin, angle;
  io::PebbleSnapshot view() const { return {gid, position, radius, velocity, spin, angle}; }
};

struct ContactRecords {
  std::vector<double> ends, normal_force, shear_force, force, point;
  std::vector<std::int32_t> wall;
  io::ContactSnapshot view() const { return {ends, normal_force, shear_force, force, point, wall}; }
};

struct BondRecords {
  std::vector<double> ends, normal_force, axial_strain;
  std::vector<std::uint8_t> broken, state;
  io::BondSnapshot view() const { return {ends, normal_force, axial_strain, broken, state}; }
};

PebbleRecords pebble_records(const core::State& state);
ContactRecords contact_records(const core::State& state);
BondRecords bond_records(const core::State& state);

}  // namespace dem::cases
