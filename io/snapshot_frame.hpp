// What one snapshot holds: this rank's records of each kind, as structures of arrays of spans
// (read only during SnapshotWriter::write). Every kind is a list of records that the writer puts
// in the file in rank order, each rank's block in the order given; which rank gives a record is
// the caller's choice, and each record must be given by exactly one rank (docs/OUTPUTS.md):
//   pebbles   the rank's owned pebbles;
//   contacts  touching pebble pairs, by the owner of the body of side 1 (a pair spanning two
//             ranks is held on both), and touching pebble-wall contacts, by the pebble's owner;
//   bonds     parallel bonds, intact and broken, by the owner of the body of pebble 1;
//   walls     display triangles of the walls, which are replicated: by rank 0 only.
// A kind a rank has nothing of is left empty (default-constructed spans). Units: SI.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace dem::io {

// The kinds of record, in the order of the file's groups and of SnapshotFrame.
enum class SnapshotKind : int { kPebbles = 0, kContacts, kBonds, kWalls };
inline constexpr int kSnapshotKinds = 4;

struct PebbleSnapshot {
  std::span<const std::int64_t> body_gid;
  std::span<const double> position;          // 3 per pebble, xyz [m]
  std::span<const double> radius;            // [m]
  std::span<const double> velocity;          // 3 per pebble [m/s]
  std::span<const double> angular_velocity;  // 3 per pebble [rad/s]
  std::span<const double> rotation_angle;    // 1 per pebble [degrees]; empty: not written
};

// A contact is drawn as a line from its side-1 end to its side-2 end: the two pebble centres, or
// the contact point on a wall and the pebble centre (the pebble is side 2 of a wall contact).
struct ContactSnapshot {
  std::span<const double> ends;          // 6 per contact: side-1 end xyz, side-2 end xyz [m]
  std::span<const double> normal_force;  // Fn, compression positive [N]
  std::span<const double> shear_force;   // |Fs| [N]
  std::span<const double> force;         // 3 per contact: force on side 2 [N]
  std::span<const double> point;         // 3 per contact: contact point [m]
  std::span<const std::int32_t> wall;    // wall index; -1 for a pebble pair
};

struct BondSnapshot {
  std::span<const double> ends;          // 6 per bond: pebble 1 centre, pebble 2 centre [m]
  std::span<const double> normal_force;  // Fn, tension positive; 0 once broken [N]
  std::span<const double> axial_strain;  // Fn / (E A) [-]
  std::span<const std::uint8_t> broken;  // 1 once broken, else 0
  std::span<const std::uint8_t> state;   // core::BondState: 3 bonded, 1 tension, 2 shear break
};

struct WallSnapshot {
  std::span<const double> corners;     // 9 per triangle: three corners xyz [m]
  std::span<const std::int32_t> wall;  // index of the wall the triangle belongs to
  std::span<const double> force;       // 3 per triangle: reaction force on its wall [N]
};

struct SnapshotFrame {
  PebbleSnapshot pebbles;
  ContactSnapshot contacts;
  BondSnapshot bonds;
  WallSnapshot walls;
};

// One snapshot of the series. `file` is relative to the output folder (normally a bare name).
struct SnapshotEntry {
  long step = 0;
  double time = 0.0;  // [s]
  std::string file;
};

// What a snapshot file holds of one kind: records over all ranks, and which fields it has (bit f
// for field f of the kind in io/snapshot_layout.cpp).
struct SnapshotKindContents {
  std::int64_t count = 0;
  std::uint32_t fields = 0;
};

// A snapshot of the series and what its file holds, per SnapshotKind.
struct IndexedSnapshot {
  SnapshotEntry entry;
  std::array<SnapshotKindContents, kSnapshotKinds> contents{};
};

}  // namespace dem::io
